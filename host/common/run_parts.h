// run_parts.h - a few tasks on threads of their own, joined, an exception passed on.
#pragma once
#include <exception>
#include <system_error>
#include <thread>
#include <vector>

namespace caustic {

// Runs task(0) here and task(1) .. task(parts - 1) on threads of their own, and returns when all
// are done, also when one throws: the first exception is rethrown then (an exception may not leave
// a thread, nor a thread be left running). A task whose thread cannot be started runs here.
template <class Task>
void run_parts(int parts, Task task) {
    std::vector<std::exception_ptr> errors(parts);
    auto guarded = [&](int p) {
        try {
            task(p);
        } catch (...) {
            errors[p] = std::current_exception();
        }
    };
    std::vector<std::thread> pool;
    pool.reserve(parts);
    for (int p = 1; p < parts; ++p) {
        try {
            pool.emplace_back(guarded, p);
        } catch (const std::system_error&) {
            guarded(p);
        }
    }
    guarded(0);
    for (auto& t : pool) t.join();
    for (auto& e : errors)
        if (e) std::rethrow_exception(e);
}

}  // namespace caustic
