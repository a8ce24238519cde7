// Fig. 5.3's plots drawn by gnuplot (Debian's gnuplot-nox, pngcairo and svg terminals): mean H_mu
// over time with the 5-95 percentile band, and the success rate over time, one curve per method.
// The data are curves.csv files (results_io.h); the script is kept beside the pictures so they can
// be re-drawn or restyled by hand.
#pragma once

#include <string>
#include <vector>

namespace qs {

struct PlotSeries {
  std::string label;       // legend entry
  std::string curves_csv;  // path of a curves.csv, absolute or relative to the plot's folder
};

// Writes <dir>/<stem>_entropy.{png,svg}, <dir>/<stem>_success.{png,svg} and <dir>/<stem>.gp.
// Returns an empty string on success, else a one-line reason (gnuplot missing or failing): plots
// are an extra, so callers warn and go on.
std::string PlotCurves(const std::vector<PlotSeries>& series, const std::string& title, double beta,
                       const std::string& dir, const std::string& stem);

}  // namespace qs
