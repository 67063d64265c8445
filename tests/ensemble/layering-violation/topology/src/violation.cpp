// Not compiled: the fixture that proves topology_layering can fail.
#include "forcenet/io/csv_table.hpp"
