// The build's commit, for run.txt (dem.cpp). Alone in its file so that a new
// commit recompiles only this.
#include "build_id.hpp"

namespace forcenet::python {

const char* build_id() noexcept { return FORCENET_BUILD_ID; }

}  // namespace forcenet::python
