// Built without MPI (Debian's libopenmpi-dev was not found): --mpi says so.
#include "archimedes/core/error.h"
#include "archimedes/pipelines/batch.h"

namespace archimedes::pipelines {

bool BatchMpiAvailable() { return false; }

BatchOutcome RunBatchMpi(const BatchRequest&, int&) {
  throw InputError("--mpi", 0,
                   "this archimedes was built without MPI: install libopenmpi-dev and rebuild "
                   "(scripts/setup does both)");
}

}  // namespace archimedes::pipelines
