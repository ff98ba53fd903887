// Importing published statistics into a model.
//
// Two CSV layouts, recognised by their header:
//  - emotion,intensity,gender,fap,name,unit,n,mean,sd   (one row per cell and
//    FAP, as ../shared/reference/ckplus-fap-statistics.csv): the FAP number,
//    name and unit must agree with the FAP table;
//  - row,faps,emotion,gender,intensity,mean,sd   (the paper's Table 2 as
//    ../shared/reference/paper-table2.csv): `faps` lists the FAP numbers that
//    share the row's statistics ("12 13"); no counts (n = 0).
// The model's FAP columns are the 33 FAPs of Table 1; FAPs without a row are
// absent cells.
#pragma once

#include <string>

#include "model/model.hpp"

namespace fapbayes {

Model ImportStatisticsCsv(const std::string& path, const Provenance& provenance);

}  // namespace fapbayes
