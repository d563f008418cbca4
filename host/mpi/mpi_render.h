// mpi_render.h - `mpirun -n N caustic render SCENE --mpi ...`: one render over the ranks of an MPI
// job, each rank a process with its own devices (mpi_render.cpp, built into caustic-mpi where
// Open MPI is installed). caustic itself does not link MPI, so it starts where MPI is not
// installed: its --mpi runs caustic-mpi from its own folder in its place (mpi_forward.cpp).
#pragma once
#include "app/render_options.h"

namespace caustic {

int run_mpi_render(const RenderCommand& cmd);

}  // namespace caustic
