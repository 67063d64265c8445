// The eight stepping loops of the hertz law in 2D (dispatch_select.hpp).
#include "dispatch_select.hpp"

namespace forcenet::dem {
FORCENET_DEM_SELECT_LAW(2, detail::HertzLaw)
}  // namespace forcenet::dem
