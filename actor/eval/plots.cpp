#include "actor/eval/plots.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "actor/eval/results_io.h"
#include "common/error.h"

namespace qs {
namespace {

// gnuplot single-quoted strings have no escapes: refuse a quote rather than mis-plot.
std::string Quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += (c == '\'' ? '"' : c);
  return out + "'";
}

const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f"};

std::string Plots(const std::vector<PlotSeries>& series, const std::string& title, double beta,
                  const std::string& stem, const std::string& ext) {
  std::string s;
  const std::string& base = stem;  // gnuplot runs in dir: the script survives the folder's rename
  // Entropy over time with the 5-95 percentile band.
  s += "set output " + Quote(base + "_entropy." + ext) + "\n";
  s += "set title " + Quote(title + ": mean belief entropy, 5-95 percentile band") + "\n";
  s += "set xlabel 'time step'\nset ylabel 'H_{/Symbol m} (bits)'\nset yrange [0:1.02]\nset key top right\n";
  std::string plot = "plot ";
  for (size_t i = 0; i < series.size(); ++i) {
    const std::string c = Quote(kColours[i % 8]), f = Quote(series[i].curves_csv);
    plot += f + " every ::1 using 1:3:4 with filledcurves fs transparent solid 0.2 noborder lc rgb " + c + " notitle, ";
    plot += f + " every ::1 using 1:2 with lines lw 2 lc rgb " + c + " title " + Quote(series[i].label) + ", ";
  }
  char b[64];
  std::snprintf(b, sizeof b, "%g", beta);
  plot += std::string(b) + " with lines dt 2 lw 1 lc rgb 'black' title " + Quote(std::string("β = ") + b) + "\n";
  s += plot;
  // Success rate over time.
  s += "set output " + Quote(base + "_success." + ext) + "\n";
  s += "set title " + Quote(title + ": episodes successful (H_{/Symbol m} < " + b + ")") + "\n";
  s += "set ylabel 'success rate (%)'\nset yrange [0:102]\nset key bottom right\n";
  plot = "plot ";
  for (size_t i = 0; i < series.size(); ++i) {
    plot += (i ? ", " : "") + Quote(series[i].curves_csv) + " every ::1 using 1:($5*100) with lines lw 2 lc rgb " +
            Quote(kColours[i % 8]) + " title " + Quote(series[i].label);
  }
  s += plot + "\n";
  return s;
}

}  // namespace

std::string PlotCurves(const std::vector<PlotSeries>& series, const std::string& title, double beta,
                       const std::string& dir, const std::string& stem) {
  if (series.empty()) return "nothing to plot";
  std::string script = "set datafile separator ','\nset grid\nset autoscale xfix\n";
  script += "set terminal pngcairo size 900,560 font ',11'\n" + Plots(series, title, beta, stem, "png");
  script += "set terminal svg size 900,560 dynamic font 'sans,11'\n" + Plots(series, title, beta, stem, "svg");
  script += "unset output\n";
  const std::string gp = (std::filesystem::path(dir) / (stem + ".gp")).string();
  try {
    WriteTextFile(gp, script);
  } catch (const IoError& e) {
    return e.what();
  }
  const std::string log = gp + ".log";
  // The command runs in dir, so its redirection names the log relative to dir.
  const std::string cmd = "cd " + Quote(dir) + " && gnuplot " + Quote(stem + ".gp") + " > " + Quote(stem + ".gp.log") + " 2>&1";
  const int rc = std::system(cmd.c_str());
  std::string why;
  if (rc != 0) {
    why = "gnuplot failed (exit " + std::to_string(rc) + ", is gnuplot-nox installed?)";
    try {
      const std::string text = ReadTextFile(log);
      const size_t nl = text.find('\n');
      if (!text.empty()) why += ": " + text.substr(0, nl);
    } catch (const IoError&) {
    }
  }
  std::error_code ec;
  if (why.empty()) std::filesystem::remove(log, ec);
  return why;
}

}  // namespace qs
