#pragma once
namespace mpsoil::app {

// Makes OpenMP threads sleep, not spin, while they wait at a barrier,
// unless the user chose OMP_WAIT_POLICY. libgomp reads the variable when it
// is loaded, before main(), so the process executes itself once more with
// it set. Why: spinning threads keep their core while another process (a
// parallel trial, a second test, a compiler) needs it, and then every
// barrier waits for a scheduler time slice — the 2-D dam-break benchmark
// ran 13x slower that way on 2 busy cores (docs/PERFORMANCE.md).
void prefer_passive_openmp_waits(char** argv);

}  // namespace mpsoil::app
