#pragma once
// PNG figures through gnuplot (Debian's gnuplot-nox, pngcairo terminal): the
// data go to a temporary folder with a script, gnuplot draws, the PNG is renamed
// into place when complete.
#include <limits>
#include <string>
#include <vector>

namespace millsim::plots {

struct Curve {
  std::string title;
  std::vector<double> x, y;
  std::string style = "lines lw 2";
};

struct Marker {  // a vertical line (a mean) with a shaded band (its interval)
  double x, lo, hi;
  std::string title;
};

// The empirical CDF of a sample as a curve (at most about 2,000 points).
Curve cdf_curve(std::vector<double> sample, const std::string& title);

void line_plot(const std::string& png, const std::string& title, const std::string& xlabel, const std::string& ylabel,
               const std::vector<Curve>& curves, const std::vector<Marker>& markers = {});

// Points with vertical 95 % intervals against one variable (a factor of a sweep),
// and an optional horizontal band (a target's value and interval).
struct ErrorPoints {
  std::string title;
  std::vector<double> x, y, lo, hi;
};
struct Band {
  double value, lo, hi;
  std::string title;
};
void error_plot(const std::string& png, const std::string& title, const std::string& xlabel,
                const std::string& ylabel, const std::vector<ErrorPoints>& series, const Band* band = nullptr,
                bool log_x = false);

// Values with vertical 95 % intervals per named category (a diagnosis's measurands),
// several series side by side, the names under the axis.
struct CategorySeries {
  std::string title;
  std::vector<double> y, lo, hi;  // NaN y: no point for that category
};
void category_plot(const std::string& png, const std::string& title, const std::string& ylabel,
                   const std::vector<std::string>& categories, const std::vector<CategorySeries>& series,
                   const Band* band = nullptr);

// A matrix of numbers with labelled rows and columns (a confusion matrix), each cell
// shaded and, when not zero, printed.
void matrix_plot(const std::string& png, const std::string& title, const std::string& xlabel, const std::string& ylabel,
                 const std::vector<std::string>& rows, const std::vector<std::string>& cols,
                 const std::vector<std::vector<double>>& v);

// Stacked panels sharing one x axis (curves against mill speed), each series points
// with 95 % intervals joined by lines, and labelled vertical reference lines.
struct Panel {
  std::string ylabel;
  std::vector<ErrorPoints> series;
};
struct VLine {
  double x;
  std::string label;
};
void error_panels(const std::string& png, const std::string& title, const std::string& xlabel,
                  const std::vector<Panel>& panels, const std::vector<VLine>& lines = {});

// One row per named item (a configuration), several series of values with horizontal
// 95 % intervals in each row, and labelled vertical reference lines.
void interval_chart(const std::string& png, const std::string& title, const std::string& xlabel,
                    const std::vector<std::string>& rows, const std::vector<CategorySeries>& series,
                    const std::vector<VLine>& lines = {});

struct Grid {
  int nx = 0, ny = 0;
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  std::vector<double> v;  // nx * ny, row-major in y; NaN = no data
};

void heat_map(const std::string& png, const std::string& title, const std::string& cblabel, const Grid& g,
              double circle_radius = 0);

// Heat maps in a table: grids[r][c] under row label r and column label c, one colour
// scale for all (the caller normalises), a circle of circle_radius on each.
void heat_map_table(const std::string& png, const std::string& title, const std::string& cblabel,
                    const std::vector<std::string>& rows, const std::vector<std::string>& cols,
                    const std::vector<std::vector<Grid>>& grids, double circle_radius = 0);

}  // namespace millsim::plots
