// The eight stepping loops of the hertz law in 3D (dispatch_select.hpp).
#include "dispatch_select.hpp"

namespace forcenet::dem {
FORCENET_DEM_SELECT_LAW(3, detail::HertzLaw)
}  // namespace forcenet::dem
