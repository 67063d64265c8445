// The stepping loops of every law in 3D (dispatch_select.hpp).
#include "dispatch_select.hpp"

namespace forcenet::dem {
template void Simulation<3>::select_dispatch();
}  // namespace forcenet::dem
