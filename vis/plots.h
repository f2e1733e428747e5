// Plots of the analysis results with VTK's Charts module (vtkChartXY in a
// vtkContextView), rendered on the same off-screen context as the scenes:
// the paper's Figs. 3, 6, 7, 9, 10, 11 and the outflow of a run.
//
// Data come as CSV tables (sim/analysis writes them; a sweep table has one
// row per run). Column names may carry their unit in brackets, e.g.
// "k_coh[N/m]": a column is found by its full name or by the name without
// the unit, and the unit goes into the axis label.
#pragma once

#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "vis/figure.h"

namespace polygran::vis {

// A CSV table: one header line, then rows; comma separated, optional double
// quotes, '#' comment lines and blank lines skipped.
struct Table {
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;

  // Index of a column by full name, or by name without "[unit]"; -1 if none.
  int find(const std::string& name) const;
  bool has(const std::string& name) const { return find(name) >= 0; }
  // The unit in brackets of the column ("" if none). Throws like numbers().
  std::string unit(const std::string& name) const;
  // A column as numbers (NaN where not numeric; "nan", "inf" understood).
  // Throws std::invalid_argument naming the available columns if absent.
  std::vector<double> numbers(const std::string& name) const;
  std::vector<std::string> strings(const std::string& name) const;
};
Table parse_csv(const std::string& text);
Table read_csv(const std::filesystem::path& csv);  // throws std::runtime_error

// One series of a plot.
struct PlotSeries {
  enum class Style { Points, Lines, LinesAndPoints };
  std::string label;  // legend entry
  std::vector<double> x, y;
  Style style = Style::Points;
};

// The smallest plot (px): room for the axes' labels and ticks.
inline constexpr int kMinPlotWidth = 200;
inline constexpr int kMinPlotHeight = 150;

struct PlotOptions {
  int width = 1200;  // px, at least kMinPlotWidth
  int height = 900;  // px, at least kMinPlotHeight
  int multisamples = 8;
  // Text is font_pt points tall when printed print_width_cm wide.
  double font_pt = 8;
  double print_width_cm = 8.5;
  std::string title, x_label, y_label;
  bool log_x = false, log_y = false;  // non-positive values are left out
  bool legend = true;                 // only with two or more series (or one drawn of several)
  enum class Corner { TopLeft, TopRight, BottomLeft, BottomRight, Right };  // Right: centre right
  // Where the legend goes, inset from the axes; where data would lie under
  // it, the corner with the fewest data under it instead.
  Corner legend_corner = Corner::TopRight;
  std::optional<std::pair<double, double>> x_range, y_range;
  // The values y can take (after y_scale), e.g. {0, 100} for a percentage:
  // y values without spread (all equal) get an axis of all of it when both
  // ends are finite, else of the value +- 10% (+- 1 at 0) cut at the end.
  std::pair<double, double> y_bounds = {-std::numeric_limits<double>::infinity(),
                                        std::numeric_limits<double>::infinity()};
  // Multipliers applied to the data (e.g. 1e-5 to plot k_coh in 1e5 N/m).
  double x_scale = 1, y_scale = 1;
  // Split the rows of a sweep table by this column's value (e.g. "series"
  // = mono15 / poly15 / poly63): one plotted series per value and column.
  std::string group_by;
};

// Any x-y plot. Series get the palette's colours and distinct markers.
Figure plot_xy(const std::vector<PlotSeries>& series, const PlotOptions& options);

// The range plot_xy gives an axis whose data lie in [lo, hi] (plot space:
// log10 of the values on a log axis; lo > hi: no data, 0..1): `given` if it
// is a range (of positive values on a log axis), else the data padded by 5%
// on each side; from_zero: data >= 0 start 2% of their span below 0, not 5%.
// Data without spread (lo == hi) get half a decade each side on a log axis;
// on a linear one all of `bounds` (the values the quantity can take) when
// both ends are finite and hold the value, else the value +- 10% of it (+- 1
// at 0) cut at a finite end of `bounds` (at 0 for from_zero), then padded.
std::pair<double, double> axis_range(double lo, double hi, bool log,
                                     const std::optional<std::pair<double, double>>& given, bool from_zero,
                                     std::pair<double, double> bounds = {-std::numeric_limits<double>::infinity(),
                                                                         std::numeric_limits<double>::infinity()});

// Series from table columns: x against each of ys (labels default to the
// column names without unit), split by options.group_by if set; rows whose
// x or y is not finite are skipped. Scales are applied by plot_xy.
std::vector<PlotSeries> table_series(const Table& table, const std::string& x,
                                     const std::vector<std::string>& ys,
                                     const std::vector<std::string>& labels,
                                     PlotSeries::Style style, const std::string& group_by = {});

// Column names of a sweep table (one row per run).
// The defaults are the columns of polygran's sweep.csv (docs/metrics.md).
// k_coh is the configured value, the one each run was given: the unclogging
// protocol sets k_coh to 0 in a run that clogged, which would move it to the
// origin.
struct SweepColumns {
  std::string k_coh = "k_coh_configured";                           // N/m
  std::string angle_A = "angle_of_repose_A";                        // deg
  std::string angle_B = "angle_of_repose_B";                        // deg
  std::string angle_C = "angle_of_repose_C";                        // deg
  std::string contact_length = "contact_length_mean";               // d (or m, per the unit)
  std::string contacts_per_particle = "contacts_per_particle_ABC";  // mean count
  std::string persistence = "contact_persistence_particles_C";      // fraction or % (Fig. 11, over particles)
};

// Paper figures from a sweep table. k_coh is plotted in 10^5 N/m unless
// options.x_scale / x_label are set; empty labels and titles get defaults.
Figure plot_angle_of_repose_AB(const Table& sweep, const SweepColumns& columns = {},
                               PlotOptions options = {});  // Fig. 6
Figure plot_angle_of_repose_C(const Table& sweep, const SweepColumns& columns = {},
                              PlotOptions options = {});  // Fig. 7
Figure plot_contact_length(const Table& sweep, const SweepColumns& columns = {},
                           PlotOptions options = {});  // Fig. 3
Figure plot_contacts_per_particle(const Table& sweep, const SweepColumns& columns = {},
                                  PlotOptions options = {});  // Fig. 9
// Fraction still in contact, plotted in % (values <= 1 are taken as fractions).
Figure plot_persistence(const Table& sweep, const SweepColumns& columns = {},
                        PlotOptions options = {});  // Fig. 11

// A table with the legend label of its run (e.g. "k_coh = 3.5·10⁵ N/m").
struct LabelledTable {
  std::string label;
  Table table;
};
// Outline power spectra, log-log, one line per run (Fig. 10); columns of
// sim/analysis's spectrum.csv by default. Wavenumber 0 is left out. Titled
// kSpectraTitle unless PlotOptions::title says otherwise.
inline constexpr const char* kSpectraTitle = "Power spectrum of the heap outline (A, B)";
Figure plot_spectra(const std::vector<LabelledTable>& runs, const std::string& x = "wavenumber",
                    const std::string& y = "power_AB", PlotOptions options = {});
// Outflow against time, one line per run and column (outflow.csv: t[s],
// below, above).
Figure plot_outflow(const std::vector<LabelledTable>& runs, const std::string& t = "t",
                    const std::vector<std::string>& ys = {"below"}, PlotOptions options = {});

// Label for a sweep's k_coh value in legends: "k_coh = 3.5·10⁵ N/m".
std::string k_coh_label(double k_coh);

// What a sweep table's plots are drawn against. The paper's figures are
// against k_coh; a sweep of another key (polygran's sweep.csv: its `key`
// column reads key=value, its `value` column the value as a number) against
// that key's value, labelled with the key and its unit. A text key's values
// are no axis (numeric false: only the per-run plots, spectra and outflow).
struct SweepAxis {
  std::string varied = "law.k_coh";  // the key
  bool over_k_coh = true;
  bool numeric = true;               // the values can be an x axis
  SweepColumns columns;              // columns.k_coh: the x column
  PlotOptions options;               // x_label and x_scale set for another key
  std::vector<std::string> run_labels;  // legend label of each row's run
};
SweepAxis sweep_axis(const Table& sweep, const PlotOptions& base = {});

}  // namespace polygran::vis
