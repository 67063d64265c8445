// The stepping loops of every law in 2D (dispatch_select.hpp).
#include "dispatch_select.hpp"

namespace forcenet::dem {
template void Simulation<2>::select_dispatch();
}  // namespace forcenet::dem
