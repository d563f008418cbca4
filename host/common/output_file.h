// output_file.h - a file that a command writes, claimed before any work: its temporary file
// (".NAME.tmpPID.EXT" in the same folder) is created at once, so a place that cannot be written is
// refused with the OS's reason before a render or a benchmark starts, whoever runs it (root
// passes every permission check of a folder, but not the file's creation in /proc). The content
// is written to the temporary file and renamed over the final name when complete: a reader never
// sees half a file, and a command that fails leaves nothing (the destructor removes the
// temporary file; a signal, remove_claimed_files_on_signals()).
#pragma once
#include <fstream>
#include <string>

namespace caustic {

class OutputFile {
public:
    OutputFile() = default;
    // Claims `path`: an InputError naming it and the reason when its folder is missing or the
    // temporary file cannot be created.
    explicit OutputFile(const std::string& path);
    OutputFile(OutputFile&& o) noexcept { *this = std::move(o); }
    OutputFile& operator=(OutputFile&& o) noexcept;
    OutputFile(const OutputFile&) = delete;
    OutputFile& operator=(const OutputFile&) = delete;
    ~OutputFile();
    bool claimed() const { return !temp_.empty(); }  // a temporary file is there to write
    const std::string& path() const { return path_; }
    const std::string& temp_path() const { return temp_; }  // where the content goes
    // The content is complete in temp_path(): renames it over path(). With `again`, a new
    // temporary file is claimed for a later version (--write-every). Throws std::runtime_error
    // ("cannot write PATH: reason").
    void commit(bool again = false);
    // Writes `text` and commits.
    void write_text(const std::string& text);
private:
    void create_temp();
    void remove_temp();
    std::string path_, temp_;
    int slot_ = -1;  // in the list a signal handler removes
};

// SIGINT, SIGTERM and SIGHUP remove every claimed temporary file and end the process as the
// signal would (the render puts its own SIGINT handler in place while it renders: Ctrl-C there
// writes what has accumulated). Called first thing by the programs.
void remove_claimed_files_on_signals();

// A text file written line by line (a CSV) into a claimed output, renamed into place by close():
// false (writes nothing) when no path was given.
class OutputStream {
public:
    OutputStream() = default;
    explicit OutputStream(const std::string& path);  // "": none; else claimed now (InputError)
    explicit operator bool() const { return file_.claimed(); }
    std::ostream& out() { return stream_; }
    template <class T>
    OutputStream& operator<<(const T& v) {
        if (file_.claimed()) stream_ << v;
        return *this;
    }
    void close();  // complete: renamed over the path (std::runtime_error if it cannot be)
    const std::string& path() const { return file_.path(); }
private:
    OutputFile file_;
    std::ofstream stream_;
};

}  // namespace caustic
