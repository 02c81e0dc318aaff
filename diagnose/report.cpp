#include "diagnose/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "plots/gnuplot.hpp"
#include "io/atomic_text.hpp"

namespace millsim::diagnose {

std::string base64(const std::string& in) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(in[i]) << 16) | (static_cast<unsigned char>(in[i + 1]) << 8) |
                       static_cast<unsigned char>(in[i + 2]);
    out += {t[v >> 18], t[(v >> 12) & 63], t[(v >> 6) & 63], t[v & 63]};
  }
  if (i + 1 == in.size()) {
    const unsigned v = static_cast<unsigned char>(in[i]) << 16;
    out += {t[v >> 18], t[(v >> 12) & 63], '=', '='};
  } else if (i + 2 == in.size()) {
    const unsigned v = (static_cast<unsigned char>(in[i]) << 16) | (static_cast<unsigned char>(in[i + 1]) << 8);
    out += {t[v >> 18], t[(v >> 12) & 63], t[(v >> 6) & 63], '='};
  }
  return out;
}

namespace {

std::string esc(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '&') o += "&amp;";
    else if (c == '"') o += "&quot;";
    else o += c;
  }
  return o;
}

std::string num(double v, const char* fmt = "%.4g") {
  if (!std::isfinite(v)) return "&ndash;";
  char b[64];
  std::snprintf(b, sizeof b, fmt, v);
  return b;
}

std::string num(const nlohmann::json& v, const char* fmt = "%.4g") {
  return v.is_number() ? num(v.get<double>(), fmt) : "&ndash;";
}

std::string img(const std::string& png, const std::string& alt) {
  std::ifstream in(png, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return "<figure><img alt=\"" + esc(alt) + "\" src=\"data:image/png;base64," + base64(s.str()) +
         "\"><figcaption>" + esc(alt) + "</figcaption></figure>\n";
}

const char* kQ = "quantiles_0_to_1_by_0.01";

// The mean quantile function over runs (a Vincent average), as a CDF curve.
plots::Curve quantile_curve(const std::vector<nlohmann::json>& runs, const char* e, const std::string& title) {
  plots::Curve c{title, {}, {}, "lines lw 2"};
  std::vector<double> q(101, 0.0);
  int n = 0;
  for (const auto& r : runs)
    if (r.contains(e) && r[e].contains(kQ)) {
      for (int k = 0; k <= 100; ++k) q[k] += r[e][kQ][k].get<double>();
      ++n;
    }
  if (!n) return c;
  for (int k = 0; k <= 100; ++k) {
    c.x.push_back(q[k] / n);
    c.y.push_back(k / 100.0);
  }
  return c;
}

}  // namespace

void write_report(const std::string& out, const nlohmann::json& rep, const nlohmann::json& lab,
                  const std::vector<nlohmann::json>& base, const std::vector<nlohmann::json>& best) {
  namespace fs = std::filesystem;
  fs::create_directories(out);
  std::vector<std::pair<std::string, std::string>> figs;  // png, caption
  const std::string best_label = rep["confirmation"].value("model", std::string());

  // 1. The gap per measurand, standardized, before and after the best effect.
  {
    std::vector<std::string> names;
    plots::CategorySeries before{"base scene (library seeds)", {}, {}, {}}, after{"with " + best_label + " (fresh seeds)", {}, {}, {}};
    std::map<std::string, nlohmann::json> aft;
    if (rep["confirmation"].contains("gaps_after"))
      for (const auto& g : rep["confirmation"]["gaps_after"]) aft[g["measurand"].get<std::string>()] = g;
    for (const auto& g : rep["gaps"]) {
      const std::string n = g["measurand"].get<std::string>();
      names.push_back(n);
      const double z = g["z"].get<double>();
      before.y.push_back(z);
      before.lo.push_back(z - 1.96);
      before.hi.push_back(z + 1.96);
      const double za = aft.count(n) ? aft[n]["z"].get<double>() : NAN;
      after.y.push_back(za);
      after.lo.push_back(za - 1.96);
      after.hi.push_back(za + 1.96);
    }
    const plots::Band zero{0, -1.96, 1.96, "no gap, 95 %"};
    std::vector<plots::CategorySeries> s = {before};
    if (!aft.empty()) s.push_back(after);
    plots::category_plot(out + "/gaps.png", "Gap per measurand: (lab - model) / its noise, with 95 % intervals",
                         "standardized gap z", names, s, &zero);
    figs.push_back({out + "/gaps.png", "The gap per measurand in units of its noise (lab and seeds), before and after the best effect"});
  }
  // 2. CDFs: lab against base against the best effect.
  for (const char* e : {"E_p", "E_k", "E_r"}) {
    if (!lab.contains(e) || !lab[e].contains(kQ)) continue;
    std::vector<plots::Curve> c = {quantile_curve({lab}, e, "lab"), quantile_curve(base, e, "base scene")};
    if (!best.empty()) c.push_back(quantile_curve(best, e, "with " + best_label));
    const std::string png = out + "/cdf_" + e + ".png";
    plots::line_plot(png, std::string("Cumulative distribution of ") + e, std::string(e) + " [J]", "F", c);
    figs.push_back({png, std::string("CDF of ") + e + ": lab, base scene, best effect (mean quantiles over seeds)"});
  }
  // 3. Zone dwell.
  {
    std::vector<std::string> zones;
    plots::CategorySeries l{"lab", {}, {}, {}}, b{"base scene", {}, {}, {}}, a{"with " + best_label, {}, {}, {}};
    std::map<std::string, nlohmann::json> aft;
    if (rep["confirmation"].contains("gaps_after"))
      for (const auto& g : rep["confirmation"]["gaps_after"]) aft[g["measurand"].get<std::string>()] = g;
    for (const auto& g : rep["gaps"]) {
      const std::string n = g["measurand"].get<std::string>();
      if (n.rfind("zones.", 0) != 0) continue;
      zones.push_back(n.substr(6));
      const double sd = g["sd"].get<double>();
      l.y.push_back(g["lab"].get<double>());
      l.lo.push_back(g["lab"].get<double>());
      l.hi.push_back(g["lab"].get<double>());
      b.y.push_back(g["base"].get<double>());
      b.lo.push_back(g["base"].get<double>() - 1.96 * sd);
      b.hi.push_back(g["base"].get<double>() + 1.96 * sd);
      const double m = aft.count(n) ? aft[n]["model"].get<double>() : NAN;
      const double sa = aft.count(n) ? aft[n]["sd"].get<double>() : NAN;
      a.y.push_back(m);
      a.lo.push_back(m - 1.96 * sa);
      a.hi.push_back(m + 1.96 * sa);
    }
    if (!zones.empty()) {
      std::vector<plots::CategorySeries> s = {l, b};
      if (!aft.empty()) s.push_back(a);
      plots::category_plot(out + "/zones.png", "Fraction of time in each zone of the cross-section (track)",
                           "fraction of samples", zones, s);
      figs.push_back({out + "/zones.png", "Zone dwell: lab against the base scene and the best effect (bars: the lab's and seeds' 95 % noise)"});
    }
  }
  // 4. Signatures of the best-ranked effects against the lab's gap.
  {
    std::vector<std::string> names;
    for (const auto& g : rep["gaps"]) names.push_back(g["measurand"].get<std::string>());
    std::vector<plots::CategorySeries> s;
    plots::CategorySeries gap{"lab gap (seed sd)", {}, {}, {}};
    for (const auto& g : rep["gaps"]) {
      const std::string n = g["measurand"].get<std::string>();
      gap.y.push_back(g["gap"].get<double>() / (g["sd"].get<double>()) );
      gap.lo.push_back(gap.y.back() - 1.96);
      gap.hi.push_back(gap.y.back() + 1.96);
    }
    s.push_back(gap);
    int shown = 0;
    for (const auto& r : rep["ranking"]) {
      const std::string m = r["model"].get<std::string>();
      if (m == "none" || m.find('+') != std::string::npos || !rep["signatures_sd_per_prior_span"].contains(m)) continue;
      plots::CategorySeries c{m + " (its prior's span)", {}, {}, {}};
      // A signature is in seed sd; the lab's gap in its own noise: the same unit when the windows match.
      for (const auto& n : names) {
        const double v = rep["signatures_sd_per_prior_span"][m].value(n, NAN);
        c.y.push_back(v);
        c.lo.push_back(v);
        c.hi.push_back(v);
      }
      s.push_back(c);
      if (++shown == 3) break;
    }
    plots::category_plot(out + "/signatures.png", "Signatures: how each measurand moves across an effect's prior (seed sd)",
                         "change / seed sd", names, s);
    figs.push_back({out + "/signatures.png", "The three best-ranked effects' signatures beside the lab's gap"});
  }

  // The page.
  std::ostringstream h;
  h << "<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\"><title>millsim diagnosis</title><style>"
       "body{font-family:sans-serif;margin:2em;max-width:1400px;color:#222}table{border-collapse:collapse;margin:1em 0}"
       "td,th{border:1px solid #bbb;padding:3px 8px;text-align:right}th{background:#eee}td.l,th.l{text-align:left}"
       "tr.sig td{background:#fde0dd}figure{margin:1em 0}img{max-width:100%;border:1px solid #ddd}"
       ".verdict{font-size:1.3em;padding:0.6em;background:#eef;border-left:5px solid #336}</style></head><body>\n";
  h << "<h1>millsim diagnosis</h1>\n<p>Lab: <code>" << esc(rep["lab"].get<std::string>()) << "</code><br>Base scene: <code>"
    << esc(rep["scene"].get<std::string>()) << "</code><br>Effects: <code>" << esc(rep["effects_file"].get<std::string>())
    << "</code><br>Library: " << rep["library"]["runs"] << " runs (" << rep["library"]["base_runs"]
    << " of the base scene; its catalogue holds " << rep["library"].value("catalogue_runs", 0)
    << " with the confirmations and labs)</p>\n";
  const std::string verdict = rep["verdict"].get<std::string>();
  std::string sentence;
  if (verdict == "no gap") sentence = "No significant gap: the base scene explains the lab within its noise.";
  else if (verdict == "effect") {
    const auto& r = rep["ranking"][0];
    sentence = "Best explanation: <b>" + esc(r["model"].get<std::string>()) + "</b>";
    for (const auto& s : r["strengths"])
      sentence += ", " + esc(s["effect"].get<std::string>()) + " = " + num(s["value"]) + " (95 % " + num(s["ci95"][0]) +
                  " to " + num(s["ci95"][1]) + ", null " + num(s["null"]) + ")" +
                  (s.value("at_prior_edge", false) ? ", at its prior's end: the fit stops there" : "");
    sentence += ", weight " + num(r["weight"], "%.2f") + ".";
  } else {
    sentence = "None of these: even the best model (" + esc(rep["best"].get<std::string>()) +
               ") leaves a residual inconsistent with the noise.";
  }
  h << "<p class=\"verdict\" id=\"verdict\">" << sentence << "</p>\n";
  h << "<h2>Signals</h2><table><tr>";
  for (const auto& [k, v] : rep["signals"].items()) h << "<th>" << esc(k) << "</th>";
  h << "</tr><tr>";
  for (const auto& [k, v] : rep["signals"].items()) h << "<td>" << esc(v.dump()) << "</td>";
  h << "</tr></table>\n";
  const auto& gy = rep["gyro"];
  h << "<h2>The gyro's range</h2><p>Fraction of gyro samples at the range: lab " << num(gy["lab_clip_fraction"], "%.3f")
    << ", base scene " << num(gy["base_clip_fraction"], "%.3f") << ". E_r mean: lab " << num(gy["lab_E_r_mean"])
    << " J; model through the gyro " << num(gy["base_E_r_mean_through_gyro"]) << " J, unclipped "
    << num(gy["base_E_r_mean_unclipped"]) << " J.</p>\n";
  h << "<h2>Where: the gap per measurand</h2><p>The lab's noise: " << esc(rep.value("lab_noise_from", std::string("?"))) << ".";
  if (rep.contains("slow_noise") && rep["slow_noise"].contains("measurands")) {
    // The measurands whose noise a longer record does not average away, the worst first.
    std::vector<std::pair<double, std::string>> slow;
    for (const auto& [k, v] : rep["slow_noise"]["measurands"].items())
      if (v["slow_fraction"].get<double>() >= 0.2) slow.push_back({v["slow_fraction"].get<double>(), k});
    std::sort(slow.rbegin(), slow.rend());
    h << " Slow part (a fifth or more of one run's variance, on " << rep["slow_noise"]["long_runs"] << " long runs of "
      << rep["slow_noise"]["pieces"] << " pieces): ";
    if (slow.empty()) h << "none";
    for (std::size_t k = 0; k < slow.size(); ++k)
      h << (k ? ", " : "") << esc(slow[k].second) << " " << num(slow[k].first, "%.2f");
    h << ".";
  }
  if (rep.contains("outliers")) {
    // A run or a piece in another regime (docs/diagnosis.md, Regime outliers): a reader
    // should see that the noise and the lab's level were taken without it.
    const auto& o = rep["outliers"];
    const int lib = o["library_runs_left_out"].get<int>();
    h << " Regime outliers left out: " << lib << " library run" << (lib == 1 ? "" : "s");
    if (lib) {
      h << " (beyond the line on ";
      bool first = true;
      for (const auto& [k, v] : o["library_runs_beyond_the_line_by_measurand"].items()) {
        h << (first ? "" : ", ") << esc(k) << " " << v;
        first = false;
      }
      h << ")";
    }
    h << "; lab pieces " << (o["lab_pieces_left_out"].empty() ? std::string("none") : esc(o["lab_pieces_left_out"].dump()));
    h << ".";
  }
  h << "</p><p>Significant (Holm, 5 % family-wise): " << rep["failing_base"] << " of "
    << rep["gaps"].size() << ".</p><table id=\"gaps\"><tr><th class=\"l\">measurand</th><th>lab</th><th>base</th><th>gap</th>"
       "<th>95 % interval</th><th>z</th><th>p</th></tr>\n";
  for (const auto& g : rep["gaps"])
    h << "<tr" << (g["significant"].get<bool>() ? " class=\"sig\"" : "") << "><td class=\"l\">"
      << esc(g["measurand"].get<std::string>()) << "</td><td>" << num(g["lab"]) << "</td><td>" << num(g["base"]) << "</td><td>"
      << num(g["gap"]) << "</td><td>" << num(g["ci95"][0]) << " to " << num(g["ci95"][1]) << "</td><td>" << num(g["z"], "%.2f")
      << "</td><td>" << num(g["p"], "%.2g") << "</td></tr>\n";
  h << "</table>\n";
  h << "<h2>Which: the effects ranked</h2><p>Score = -2 log likelihood + " << num(rep["penalty_per_strength"], "%.2f")
    << " per fitted strength (chi-square 1 at 5 % over the effects: an effect must beat the base by that much)."
    << (rep["pairs_tried"].get<bool>() ? " No single effect sufficed: pairs were tried." : "")
    << " Weakest detectable: the strength nearest the null whose change alone would beat the base by that"
       " penalty, against this record's noise; shift at prior end: the change across the whole prior, in units"
       " of that noise."
    << "</p><table id=\"ranking\"><tr><th>rank</th><th class=\"l\">model</th><th class=\"l\">family</th><th>weight</th><th>score</th>"
       "<th>residual chi2</th><th>p (residual)</th><th class=\"l\">fitted strength (95 %)</th>"
       "<th>weakest detectable</th><th>shift at prior end</th></tr>\n";
  int rank = 0;
  for (const auto& r : rep["ranking"]) {
    std::string st;
    if (r.contains("strengths"))
      for (const auto& s : r["strengths"])
        st += esc(s["effect"].get<std::string>()) + " = " + num(s["value"]) + " [" + num(s["ci95"][0]) + ", " +
              num(s["ci95"][1]) + "] " + esc(s["unit"].get<std::string>()) +
              (s.value("at_prior_edge", false) ? " (prior's end)" : "") + "; ";
    h << "<tr><td>" << ++rank << "</td><td class=\"l\">" << esc(r["model"].get<std::string>()) << "</td><td class=\"l\">"
      << esc(r.value("family", r["model"].get<std::string>())) << "</td><td>" << num(r["weight"], "%.3f") << "</td><td>" << num(r["score"], "%.2f") << "</td><td>" << num(r["chi2"], "%.1f")
      << "</td><td>" << num(r["p_residual"], "%.2g") << "</td><td class=\"l\">" << st << "</td>";
    const std::string m = r["model"].get<std::string>();
    if (rep.contains("detectability") && rep["detectability"].contains(m))
      h << "<td>" << num(rep["detectability"][m]["weakest_detectable"]) << "</td><td>"
        << num(rep["detectability"][m]["shift_at_prior_end"], "%.1f") << "</td>";
    else
      h << "<td></td><td></td>";
    h << "</tr>\n";
    if (rank == 25) break;
  }
  h << "</table>\n";
  const auto& c = rep["confirmation"];
  h << "<h2>How far: the best effect rerun on fresh seeds</h2>";
  if (c.contains("failing_after")) {
    auto orders = [](const nlohmann::json& v) {
      std::string s;
      for (const auto& x : v) s += (s.empty() ? "" : ", ") + x.dump();
      return s.empty() ? std::string("&ndash;") : s;
    };
    h << "<table id=\"confirmation\"><tr><th class=\"l\"></th><th>base scene</th><th>with " << esc(best_label)
      << "</th></tr><tr><td class=\"l\">failing measurands</td><td>" << c["failing_before"] << "</td><td>"
      << c["failing_after"] << "</td></tr><tr><td class=\"l\">sum of z^2</td><td>" << num(c["sum_z2_before"], "%.1f")
      << "</td><td>" << num(c["sum_z2_after"], "%.1f") << "</td></tr><tr><td class=\"l\">model order per run (thesis)</td><td>"
      << orders(c["model_order_before"]) << "</td><td>" << orders(c["model_order_after"]) << "</td></tr></table>\n";
  } else {
    h << "<p>No confirmation runs.</p>\n";
  }
  h << "<h2>Figures</h2>\n";
  for (const auto& [png, cap] : figs) h << img(png, cap);
  h << "<p>Numbers: report.json. Method: docs/diagnosis.md.</p></body></html>\n";
  const std::string path = out + "/report.html";
  io::write_text_atomically(path, h.str());
}

}  // namespace millsim::diagnose
