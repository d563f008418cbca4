// mpi_forward.cpp - caustic's --mpi (mpi_render.h): caustic-mpi, beside this program, takes the
// process over with the same arguments (and mpirun's environment, which MPI_Init reads).
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "common/input_error.h"
#include "mpi_render.h"

namespace caustic {

int run_mpi_render(const RenderCommand&) {
    std::error_code ec;
    std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
    std::filesystem::path mpi = self.parent_path() / "caustic-mpi";
    if (ec || !std::filesystem::exists(mpi, ec))
        throw InputError("--mpi", 0, "this caustic was built without MPI: install Open MPI (libopenmpi-dev, openmpi-bin) and build again, "
                                     "which adds caustic-mpi beside caustic");
    // this process's own arguments, as it was started
    std::ifstream in("/proc/self/cmdline", std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    std::string all = ss.str();
    std::vector<std::string> args;
    for (size_t i = 0; i < all.size();) {
        size_t end = all.find('\0', i);
        if (end == std::string::npos) end = all.size();
        args.push_back(all.substr(i, end - i));
        i = end + 1;
    }
    std::vector<char*> argv;
    std::string program = mpi.string();
    argv.push_back(program.data());
    for (size_t i = 1; i < args.size(); ++i) argv.push_back(args[i].data());
    argv.push_back(nullptr);
    execv(program.c_str(), argv.data());
    throw std::runtime_error("cannot run " + program + ": " + std::strerror(errno));
}

}  // namespace caustic
