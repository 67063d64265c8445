// The eight stepping loops of the linear law in 2D (dispatch_select.hpp).
#include "dispatch_select.hpp"

namespace forcenet::dem {
FORCENET_DEM_SELECT_LAW(2, detail::LinearLaw)
}  // namespace forcenet::dem
