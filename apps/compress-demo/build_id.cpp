// The build's commit, for run.txt (demo.hpp). Alone in its file so that a new
// commit recompiles only this.
#include "build_id.hpp"
#include "demo.hpp"

namespace compress_demo {

const char* build_id() noexcept { return FORCENET_BUILD_ID; }

}  // namespace compress_demo
