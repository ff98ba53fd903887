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
//
// The second CK+ set (../shared/reference/ckplus-2/, its README defines the
// files) is a folder: cells.csv (reference,emotion,intensity,gender,fap,name,
// unit,n,mean,sd) and scatter.csv (reference,emotion,intensity,gender,fap_i,
// fap_j,scatter, the upper triangle of each cell's scatter matrix). One
// reference is imported ("own-neutral" or "mean-neutral"); each cell's m2 is
// taken from the scatter diagonal and its sd from that m2 (the scatter has
// 10 significant digits, cells.csv's sd only 4 decimals); a diagonal that
// disagrees with cells.csv's sd by more than 1e-4 relative is an error.
// The model records the reference; mean-neutral has the neutral class
// (intensity none) besides the six emotions' mild and strong cells.
#pragma once

#include <string>

#include "model/model.hpp"

namespace fapbayes {

Model ImportStatisticsCsv(const std::string& path, const Provenance& provenance);
Model ImportCkplus2(const std::string& folder, const std::string& reference, const Provenance& provenance);

}  // namespace fapbayes
