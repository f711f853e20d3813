// Forwarding header: the file formats live in nf/core/io/.
#include "nf/core/io/csv_table.h"  // IWYU pragma: export
