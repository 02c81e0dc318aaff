#include "plots/gnuplot.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace millsim::plots {
namespace {

namespace fs = std::filesystem;

struct Scratch {
  fs::path dir;
  Scratch() {
    static int counter = 0;
    dir = fs::temp_directory_path() / ("millsim-plot-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    fs::create_directories(dir);
  }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

std::string quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) out += (c == '"' ? '\'' : c);
  return out + "\"";
}

void run(const Scratch& sc, const std::string& script, const std::string& png, const std::string& size = "900,650") {
  const fs::path sp = sc.dir / "plot.gp", tmp = png + ".tmp.png";
  std::ofstream(sp) << "set terminal pngcairo size " << size << " enhanced font 'DejaVu Sans,11'\nset output "
                    << quote(tmp.string()) << "\n" << script;
  const std::string cmd = "gnuplot " + quote(sp.string()) + " 2> " + quote((sc.dir / "err").string());
  if (std::system(cmd.c_str()) != 0) {
    std::error_code ec;
    fs::remove(tmp, ec);  // no half-drawn figure left beside the real ones
    std::ifstream e(sc.dir / "err");
    std::string line;
    std::getline(e, line);
    throw std::runtime_error("gnuplot failed for " + png + ": " + line);
  }
  fs::rename(tmp, png);
}

}  // namespace

Curve cdf_curve(std::vector<double> x, const std::string& title) {
  std::sort(x.begin(), x.end());
  Curve c;
  c.title = title;
  const std::size_t step = std::max<std::size_t>(1, x.size() / 2000);
  for (std::size_t i = 0; i < x.size(); i += step) {
    c.x.push_back(x[i]);
    c.y.push_back(static_cast<double>(i + 1) / x.size());
  }
  return c;
}

void line_plot(const std::string& png, const std::string& title, const std::string& xlabel, const std::string& ylabel,
               const std::vector<Curve>& curves, const std::vector<Marker>& markers) {
  Scratch sc;
  std::string script = "set title " + quote(title) + "\nset xlabel " + quote(xlabel) + "\nset ylabel " +
                       quote(ylabel) + "\nset grid\nset key bottom right\n";
  const char* colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e"};
  for (std::size_t k = 0; k < markers.size(); ++k) {
    const Marker& m = markers[k];
    const std::string c = colours[k % 5];
    script += "set object " + std::to_string(k + 1) + " rect from " + std::to_string(m.lo) + ", graph 0 to " +
              std::to_string(m.hi) + ", graph 1 fc rgb '" + c + "' fs transparent solid 0.15 noborder behind\n";
    script += "set arrow " + std::to_string(k + 1) + " from " + std::to_string(m.x) + ", graph 0 to " +
              std::to_string(m.x) + ", graph 1 nohead dt 2 lc rgb '" + c + "'\n";
  }
  script += "plot ";
  for (std::size_t k = 0; k < curves.size(); ++k) {
    const fs::path data = sc.dir / ("c" + std::to_string(k) + ".dat");
    std::ofstream d(data);
    d.precision(10);
    for (std::size_t i = 0; i < curves[k].x.size(); ++i) d << curves[k].x[i] << " " << curves[k].y[i] << "\n";
    script += (k ? ", " : "") + quote(data.string()) + " using 1:2 with " + curves[k].style + " lc rgb '" +
              colours[k % 5] + "' title " + quote(curves[k].title) + " noenhanced";
  }
  for (std::size_t k = 0; k < markers.size(); ++k)
    script += ", keyentry with lines dt 2 lw 2 lc rgb '" + std::string(colours[k % 5]) + "' title " +
              quote("mean and 95 % interval: " + markers[k].title) + " noenhanced";
  script += "\n";
  run(sc, script, png);
}

void error_plot(const std::string& png, const std::string& title, const std::string& xlabel,
                const std::string& ylabel, const std::vector<ErrorPoints>& series, const Band* band, bool log_x) {
  Scratch sc;
  std::string script = "set title " + quote(title) + " noenhanced\nset xlabel " + quote(xlabel) +
                       " noenhanced\nset ylabel " + quote(ylabel) + " noenhanced\nset grid\nset key outside bottom center horizontal\nset offsets graph 0.05, graph 0.05, 0, 0\n";
  if (log_x) script += "set logscale x\n";
  const char* colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e"};
  // The range holds the target's band too: a target far from every run is the finding.
  double y0 = INFINITY, y1 = -INFINITY;
  for (const auto& e : series)
    for (std::size_t i = 0; i < e.lo.size(); ++i) {
      y0 = std::min(y0, e.lo[i]);
      y1 = std::max(y1, e.hi[i]);
    }
  if (band) {
    y0 = std::min(y0, band->lo);
    y1 = std::max(y1, band->hi);
  }
  if (std::isfinite(y0) && std::isfinite(y1) && y1 > y0) {
    const double pad = 0.05 * (y1 - y0);
    script += "set yrange [" + std::to_string(y0 - pad) + ":" + std::to_string(y1 + pad) + "]\n";
  }
  if (band) {
    script += "set object 1 rect from graph 0, first " + std::to_string(band->lo) + " to graph 1, first " +
              std::to_string(band->hi) + " fc rgb '#808080' fs transparent solid 0.2 noborder behind\n";
    script += "set arrow 1 from graph 0, first " + std::to_string(band->value) + " to graph 1, first " +
              std::to_string(band->value) + " nohead dt 2 lw 2 lc rgb '#404040'\n";
  }
  script += "plot ";
  for (std::size_t k = 0; k < series.size(); ++k) {
    const fs::path data = sc.dir / ("e" + std::to_string(k) + ".dat");
    std::ofstream d(data);
    d.precision(10);
    const ErrorPoints& e = series[k];
    for (std::size_t i = 0; i < e.x.size(); ++i) d << e.x[i] << " " << e.y[i] << " " << e.lo[i] << " " << e.hi[i] << "\n";
    script += (k ? ", " : "") + quote(data.string()) + " using 1:2:3:4 with yerrorbars pt 7 ps 0.8 lc rgb '" +
              colours[k % 5] + "' title " + quote(e.title) + " noenhanced";
  }
  if (band) script += ", keyentry with lines dt 2 lw 2 lc rgb '#404040' title " + quote(band->title) + " noenhanced";
  script += "\n";
  run(sc, script, png);
}

void heat_map(const std::string& png, const std::string& title, const std::string& cblabel, const Grid& g,
              double circle_radius) {
  Scratch sc;
  const fs::path data = sc.dir / "grid.dat";
  {
    std::ofstream d(data);
    const double dx = (g.x1 - g.x0) / g.nx, dy = (g.y1 - g.y0) / g.ny;
    for (int j = 0; j < g.ny; ++j) {
      for (int i = 0; i < g.nx; ++i) {
        const double v = g.v[static_cast<std::size_t>(j) * g.nx + i];
        d << g.x0 + (i + 0.5) * dx << " " << g.y0 + (j + 0.5) * dy << " ";
        if (std::isnan(v))
          d << "NaN\n";
        else
          d << v << "\n";
      }
      d << "\n";
    }
  }
  std::string script = "set title " + quote(title) + "\nset xlabel 'x [m] (+x: lifted side)'\nset ylabel 'y [m]'\n" +
                       "set size ratio -1\nset cblabel " + quote(cblabel) +
                       "\nset palette defined (0 '#000030', 1 '#2050c0', 2 '#30b0a0', 3 '#f0e040', 4 '#ff4010')\n" +
                       "set xrange [" + std::to_string(g.x0) + ":" + std::to_string(g.x1) + "]\nset yrange [" +
                       std::to_string(g.y0) + ":" + std::to_string(g.y1) + "]\n";
  if (circle_radius > 0)
    script += "set object 1 circle at 0,0 size " + std::to_string(circle_radius) + " fs empty border lc rgb 'black' front\n";
  script += "plot " + quote(data.string()) + " using 1:2:3 with image notitle\n";
  run(sc, script, png);
}

void category_plot(const std::string& png, const std::string& title, const std::string& ylabel,
                   const std::vector<std::string>& categories, const std::vector<CategorySeries>& series,
                   const Band* band) {
  Scratch sc;
  const std::size_t n = categories.size();
  // Wide enough that every measurand's name stays legible under its point.
  const int width = std::max(900, static_cast<int>(60 + 26 * n));
  std::string script = "set title " + quote(title) + " noenhanced\nset ylabel " + quote(ylabel) +
                       " noenhanced\nset grid ytics\nset key outside top center horizontal\nset bmargin 12\n"
                       "set xtics rotate by -60 left noenhanced font ',9'\nset xrange [-0.7:" +
                       std::to_string(static_cast<double>(n) - 0.3) + "]\n";
  script += "set xtics (";
  for (std::size_t i = 0; i < n; ++i) script += (i ? ", " : "") + quote(categories[i]) + " " + std::to_string(i);
  script += ")\n";
  if (band) {
    script += "set object 1 rect from graph 0, first " + std::to_string(band->lo) + " to graph 1, first " +
              std::to_string(band->hi) + " fc rgb '#808080' fs transparent solid 0.2 noborder behind\n";
    script += "set arrow 1 from graph 0, first " + std::to_string(band->value) + " to graph 1, first " +
              std::to_string(band->value) + " nohead dt 2 lw 1 lc rgb '#404040'\n";
  }
  const char* colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e"};
  script += "plot ";
  const double step = series.size() > 1 ? 0.5 / static_cast<double>(series.size() - 1) : 0;
  for (std::size_t k = 0; k < series.size(); ++k) {
    const fs::path data = sc.dir / ("c" + std::to_string(k) + ".dat");
    std::ofstream d(data);
    d.precision(10);
    const CategorySeries& e = series[k];
    const double off = series.size() > 1 ? -0.25 + step * static_cast<double>(k) : 0;
    for (std::size_t i = 0; i < e.y.size() && i < n; ++i)
      if (std::isfinite(e.y[i])) d << static_cast<double>(i) + off << " " << e.y[i] << " " << e.lo[i] << " " << e.hi[i] << "\n";
    script += (k ? ", " : "") + quote(data.string()) + " using 1:2:3:4 with yerrorbars pt 7 ps 0.8 lc rgb '" +
              colours[k % 5] + "' title " + quote(e.title) + " noenhanced";
  }
  if (band) script += ", keyentry with lines dt 2 lw 1 lc rgb '#404040' title " + quote(band->title) + " noenhanced";
  script += "\n";
  run(sc, script, png, std::to_string(width) + ",650");
}

void matrix_plot(const std::string& png, const std::string& title, const std::string& xlabel, const std::string& ylabel,
                 const std::vector<std::string>& rows, const std::vector<std::string>& cols,
                 const std::vector<std::vector<double>>& v) {
  Scratch sc;
  const fs::path data = sc.dir / "m.dat";
  {
    std::ofstream d(data);
    for (std::size_t i = 0; i < rows.size(); ++i)
      for (std::size_t j = 0; j < cols.size(); ++j) d << j << " " << i << " " << v[i][j] << "\n";
  }
  const int side = std::max(700, static_cast<int>(240 + 34 * std::max(rows.size(), cols.size())));
  std::string script = "set title " + quote(title) + " noenhanced\nset xlabel " + quote(xlabel) +
                       " noenhanced\nset ylabel " + quote(ylabel) +
                       " noenhanced\nunset key\nset palette defined (0 '#ffffff', 1 '#6baed6', 2 '#08306b')\n"
                       "set xtics rotate by -60 left noenhanced font ',9'\nset ytics noenhanced font ',9'\nset bmargin 10\n";
  script += "set xrange [-0.5:" + std::to_string(static_cast<double>(cols.size()) - 0.5) + "]\nset yrange [" +
            std::to_string(static_cast<double>(rows.size()) - 0.5) + ":-0.5]\n";
  script += "set xtics (";
  for (std::size_t j = 0; j < cols.size(); ++j) script += (j ? ", " : "") + quote(cols[j]) + " " + std::to_string(j);
  script += ")\nset ytics (";
  for (std::size_t i = 0; i < rows.size(); ++i) script += (i ? ", " : "") + quote(rows[i]) + " " + std::to_string(i);
  script += ")\n";
  script += "plot " + quote(data.string()) + " using 1:2:3 with image, " + quote(data.string()) +
            " using 1:2:($3 > 0 ? sprintf('%g', $3) : '') with labels font ',9'\n";
  run(sc, script, png, std::to_string(side) + "," + std::to_string(side));
}

namespace {

const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#17becf"};

std::string vlines_script(const std::vector<VLine>& lines, bool labels) {
  std::string s;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string x = std::to_string(lines[i].x);
    s += "set arrow " + std::to_string(100 + i) + " from first " + x + ", graph 0 to first " + x +
         ", graph 1 nohead dt 3 lw 1 lc rgb '#606060' back\n";
    // Staggered in height: reference speeds sit close together (Davis 100, Rose 104).
    if (labels)
      s += "set label " + std::to_string(100 + i) + " " + quote(lines[i].label) + " at first " + x + ", graph " +
           (i % 2 ? "1.09" : "1.03") + " center font ',9' noenhanced\n";
  }
  return s;
}

void write_grid(const fs::path& data, const Grid& g) {
  std::ofstream d(data);
  const double dx = (g.x1 - g.x0) / g.nx, dy = (g.y1 - g.y0) / g.ny;
  for (int j = 0; j < g.ny; ++j) {
    for (int i = 0; i < g.nx; ++i) {
      const double v = g.v[static_cast<std::size_t>(j) * g.nx + i];
      d << g.x0 + (i + 0.5) * dx << " " << g.y0 + (j + 0.5) * dy << " ";
      if (std::isnan(v)) d << "NaN\n";
      else d << v << "\n";
    }
    d << "\n";
  }
}

}  // namespace

void error_panels(const std::string& png, const std::string& title, const std::string& xlabel,
                  const std::vector<Panel>& panels, const std::vector<VLine>& lines) {
  Scratch sc;
  const std::size_t n = panels.size();
  // Equal panels on the left, the key once on the right beside the first.
  std::string script = "set multiplot layout " + std::to_string(n) + ",1 title " + quote(title) +
                       " noenhanced margins 0.08,0.74,0.07,0.92 spacing 0.06\n" +
                       "set grid\nset offsets graph 0.02, graph 0.02, graph 0.05, graph 0.05\n";
  for (std::size_t p = 0; p < n; ++p) {
    script += "unset label\nunset arrow\n" + vlines_script(lines, p == 0);
    script += "set ylabel " + quote(panels[p].ylabel) + " noenhanced\n";
    script += p + 1 == n ? "set xlabel " + quote(xlabel) + " noenhanced\n" : "unset xlabel\n";
    script += p == 0 ? "set key at screen 0.99, screen 0.9 right top Left reverse spacing 1.3 font ',10'\n" : "set key off\n";
    std::string terms;
    int with_data = 0;
    for (std::size_t k = 0; k < panels[p].series.size(); ++k) {
      const ErrorPoints& e = panels[p].series[k];
      const fs::path data = sc.dir / ("p" + std::to_string(p) + "_" + std::to_string(k) + ".dat");
      std::ofstream d(data);
      d.precision(10);
      int points = 0;
      for (std::size_t i = 0; i < e.x.size(); ++i)
        if (std::isfinite(e.y[i])) {
          d << e.x[i] << " " << e.y[i] << " " << e.lo[i] << " " << e.hi[i] << "\n";
          ++points;
        }
      // A series without points keeps its colour and its key entry.
      const std::string style = "lc rgb '" + std::string(kColours[k % 7]) + "' title " + quote(e.title) + " noenhanced";
      with_data += points > 0;
      terms += (terms.empty() ? "" : ", ") +
               (points ? quote(data.string()) + " using 1:2:3:4 with yerrorlines pt 7 ps 0.6 lw 1.5 " + style
                       : "keyentry with yerrorlines pt 7 ps 0.6 lw 1.5 " + style);
    }
    if (with_data) {
      script += "set xrange [*:*]\nset yrange [*:*]\nplot " + terms + "\n";
    } else {
      // Nothing run yet: an empty frame over the reference lines.
      double x0 = 0, x1 = 1;
      if (!lines.empty()) {
        x0 = x1 = lines[0].x;
        for (const VLine& l : lines) x0 = std::min(x0, l.x), x1 = std::max(x1, l.x);
        x0 -= 10, x1 += 10;
      }
      script += "set xrange [" + std::to_string(x0) + ":" + std::to_string(x1) + "]\nset yrange [0:1]\nplot 1/0 notitle\n";
    }
  }
  script += "unset multiplot\n";
  run(sc, script, png, "1300," + std::to_string(120 + 260 * n));
}

void interval_chart(const std::string& png, const std::string& title, const std::string& xlabel,
                    const std::vector<std::string>& rows, const std::vector<CategorySeries>& series,
                    const std::vector<VLine>& lines) {
  Scratch sc;
  const std::size_t n = rows.size();
  // Row i at height n - 1 - i: the first row on top, as it reads in a table.
  std::string script = "set title " + quote(title) + " noenhanced offset 0,2\nset xlabel " + quote(xlabel) +
                       " noenhanced\nset grid xtics\nset key outside bottom center horizontal\nset lmargin 24\nset tmargin 5\n" +
                       "set yrange [-0.7:" + std::to_string(static_cast<double>(n) - 0.3) + "]\nset ytics (";
  for (std::size_t i = 0; i < n; ++i) script += (i ? ", " : "") + quote(rows[i]) + " " + std::to_string(n - 1 - i);
  script += ") noenhanced\n" + vlines_script(lines, true);
  // The range holds the reference lines and every interval, so an empty chart still draws.
  double x0 = INFINITY, x1 = -INFINITY;
  for (const VLine& l : lines) x0 = std::min(x0, l.x), x1 = std::max(x1, l.x);
  for (const auto& e : series)
    for (std::size_t i = 0; i < e.y.size(); ++i)
      if (std::isfinite(e.y[i])) x0 = std::min(x0, e.lo[i]), x1 = std::max(x1, e.hi[i]);
  if (std::isfinite(x0) && x1 > x0)
    script += "set xrange [" + std::to_string(x0 - 0.08 * (x1 - x0)) + ":" + std::to_string(x1 + 0.08 * (x1 - x0)) + "]\n";
  script += "plot ";
  const double step = series.size() > 1 ? 0.5 / static_cast<double>(series.size() - 1) : 0;
  for (std::size_t k = 0; k < series.size(); ++k) {
    const fs::path data = sc.dir / ("r" + std::to_string(k) + ".dat");
    std::ofstream d(data);
    d.precision(10);
    const CategorySeries& e = series[k];
    const double off = series.size() > 1 ? -0.25 + step * static_cast<double>(k) : 0;
    int points = 0;
    for (std::size_t i = 0; i < e.y.size() && i < n; ++i)
      if (std::isfinite(e.y[i])) {
        d << e.y[i] << " " << static_cast<double>(n - 1 - i) - off << " " << e.lo[i] << " " << e.hi[i] << "\n";
        ++points;
      }
    const std::string style = "pt 7 ps 1 lc rgb '" + std::string(kColours[k % 7]) + "' title " + quote(e.title) + " noenhanced";
    if (points) script += std::string(script.back() == ' ' ? "" : ", ") + quote(data.string()) + " using 1:2:3:4 with xerrorbars " + style;
  }
  if (script.back() == ' ') script += "1/0 notitle";  // no series has a point yet
  script += "\n";
  run(sc, script, png, "1000," + std::to_string(200 + 70 * n));
}

void heat_map_table(const std::string& png, const std::string& title, const std::string& cblabel,
                    const std::vector<std::string>& rows, const std::vector<std::string>& cols,
                    const std::vector<std::vector<Grid>>& grids, double circle_radius) {
  Scratch sc;
  const std::size_t nr = rows.size(), nc = cols.size();
  std::string script = "set multiplot layout " + std::to_string(nr) + "," + std::to_string(nc) + " title " + quote(title) +
                       " noenhanced\nset size ratio -1\nunset xtics\nunset ytics\nunset colorbox\nset cbrange [0:1]\n" +
                       "set palette defined (0 '#ffffff', 0.02 '#d0e0f8', 0.3 '#2050c0', 0.6 '#30b0a0', 0.85 '#f0e040', 1 '#ff4010')\n" +
                       "set lmargin 1\nset rmargin 1\nset tmargin 2\nset bmargin 1\n";
  (void)cblabel;
  for (std::size_t r = 0; r < nr; ++r)
    for (std::size_t c = 0; c < nc; ++c) {
      const Grid& g = grids[r][c];
      script += "set title " + quote(rows[r] + ", " + cols[c]) + " noenhanced font ',9'\n";
      script += "set xrange [" + std::to_string(g.x0) + ":" + std::to_string(g.x1) + "]\nset yrange [" +
                std::to_string(g.y0) + ":" + std::to_string(g.y1) + "]\n";
      if (circle_radius > 0)
        script += "set object 1 circle at 0,0 size " + std::to_string(circle_radius) + " fs empty border lc rgb 'black' front\n";
      if (g.v.empty()) {
        script += "plot NaN notitle\n";
        continue;
      }
      const fs::path data = sc.dir / ("g" + std::to_string(r) + "_" + std::to_string(c) + ".dat");
      write_grid(data, g);
      script += "plot " + quote(data.string()) + " using 1:2:3 with image notitle\n";
    }
  script += "unset multiplot\n";
  run(sc, script, png, std::to_string(40 + 230 * nc) + "," + std::to_string(60 + 240 * nr));
}

}  // namespace millsim::plots
