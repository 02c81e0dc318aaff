#include "diagnose/blind.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include "core/error.hpp"
#include "io/atomic_text.hpp"
#include "lab/lab_export.hpp"
#include "measure/json_file.hpp"
#include "measure/run_reader.hpp"
#include "plots/gnuplot.hpp"

namespace millsim::diagnose {

namespace fs = std::filesystem;


std::vector<BlindCase> draw_cases(const EffectsFile& fx, const BlindOptions& o) {
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int E = static_cast<int>(fx.effects.size());
  const double p_none = o.p_none >= 0 ? o.p_none : 1.0 / (E + 1);
  std::vector<BlindCase> out;
  for (int i = 0; i < o.cases; ++i) {
    BlindCase c;
    c.index = i;
    const double a = u(rng), b = u(rng);  // always two draws, so case i does not depend on earlier outcomes
    if (a >= p_none) {
      const int k = std::min(E - 1, static_cast<int>((a - p_none) / (1 - p_none) * E));
      const Effect& e = fx.effects[k];
      c.truth = e.name;
      const double x0 = axis(e, e.lo), x1 = axis(e, e.hi);
      c.strength = strength_at(e, x0 + (x1 - x0) * b);
      if (e.integer) c.strength = std::round(c.strength);
    }
    out.push_back(c);
  }
  return out;
}

nlohmann::json score_case(const BlindCase& c, const nlohmann::json& rep, const Effect* truth) {
  nlohmann::json s;
  const std::string verdict = rep["verdict"].get<std::string>();
  // What the diagnosis says in one word: "none" (no gap), an effect, a pair, or "unexplained".
  std::string said = verdict == "no gap" ? "none" : verdict == "none of these" ? "unexplained" : rep["best"].get<std::string>();
  s["truth"] = c.truth;
  s["strength"] = std::isfinite(c.strength) ? nlohmann::json(c.strength) : nlohmann::json();
  s["said"] = said;
  s["top1"] = said == c.truth;
  int rank = 0, truth_rank = -1;
  for (const auto& r : rep["ranking"]) {
    ++rank;
    if (r["model"].get<std::string>() == c.truth) {
      truth_rank = rank;
      break;
    }
  }
  s["truth_rank"] = truth_rank;
  // The family: an effect whose look-alike (same family) is said counts as a family hit.
  const std::string fam = truth ? truth->family_name() : c.truth;
  std::string said_fam = said;
  if (verdict == "effect" && !rep["ranking"].empty()) said_fam = rep["ranking"][0].value("family", said);
  s["top1_family"] = said_fam == fam;
  bool fam3 = false;
  rank = 0;
  for (const auto& r : rep["ranking"])
    if (++rank <= 3) fam3 = fam3 || r.value("family", r["model"].get<std::string>()) == fam;
  s["top3_family"] = fam3;
  s["top3"] = truth_rank >= 1 && truth_rank <= 3;
  s["none_case"] = c.truth == "none";
  s["none_right"] = c.truth == "none" && said == "none";
  if (c.truth != "none")
    for (const auto& r : rep["ranking"])
      if (r["model"].get<std::string>() == c.truth) {
        const auto& st = r["strengths"][0];
        s["fitted"] = st["value"];
        s["ci95"] = st["ci95"];
        s["interval_holds"] = st["ci95"][0].get<double>() <= c.strength && c.strength <= st["ci95"][1].get<double>();
      }
  // Whether the drawn strength lies beyond the weakest strength this record could
  // show (its expected shift beats the no-gap penalty): below it "no gap" is the
  // honest answer, and the summary counts such cases apart as well as together.
  if (truth && rep.contains("detectability") && rep["detectability"].contains(c.truth)) {
    const auto& wd = rep["detectability"][c.truth]["weakest_detectable"];
    s["weakest_detectable"] = wd;
    s["detectable"] = !wd.is_null() && std::abs(axis(*truth, c.strength)) >= std::abs(axis(*truth, wd.get<double>()));
  }
  const auto& conf = rep["confirmation"];
  s["failing_before"] = rep["failing_base"];
  s["failing_after"] = conf.contains("failing_after") ? conf["failing_after"] : nlohmann::json();
  return s;
}

nlohmann::json run_blind(Library& lib, Library& labs, const std::string& out, const BlindOptions& o,
                         const SlowNoise* slow) {
  fs::create_directories(out + "/cases");
  const std::vector<BlindCase> cases = draw_cases(lib.effects(), o);
  std::map<std::string, const Effect*> by_name;
  for (const Effect& e : lib.effects().effects) by_name[e.name] = &e;
  // Every case's lab run at once, at seeds the library never uses.
  std::vector<Setting> settings;
  std::vector<std::vector<std::int64_t>> seeds;
  for (const auto& c : cases) {
    Setting s;
    if (c.truth != "none") {
      s.effects = {by_name.at(c.truth)};
      s.strengths = {c.strength};
    }
    settings.push_back(s);
    seeds.push_back({1000000 + c.index});
  }
  std::fprintf(stderr, "millsim diagnose-blind: %zu lab runs\n", cases.size());
  const auto made = labs.run_batch(settings, seeds, "lab");
  nlohmann::json rows = nlohmann::json::array();
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const auto& c = cases[i];
    char name[32];
    std::snprintf(name, sizeof name, "case-%03d", c.index);
    const std::string dir = out + "/cases/" + name;
    if (made[i].empty()) {
      rows.push_back({{"case", c.index}, {"truth", c.truth}, {"error", "the lab run failed"}});
      continue;
    }
    const auto t0 = std::chrono::steady_clock::now();
    const std::string lab = dir + "/lab";
    if (!fs::exists(lab + "/meta.toml")) {
      fs::create_directories(dir);
      measure::BodySeries b = measure::read_run(made[i].front().file, lib.effects().body);
      lab::keep_from(b, made[i].front().measure["window_s"][0].get<double>());
      lab::export_lab(b, lab);
    }
    PipelineOptions po = o.pipeline;
    po.confirm_seed0 = 3000000 + 100 * static_cast<std::int64_t>(c.index);
    const nlohmann::json rep = diagnose_lab(lib, lab, dir, po, slow);
    nlohmann::json s = score_case(c, rep, c.truth == "none" ? nullptr : by_name.at(c.truth));
    s["case"] = c.index;
    s["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    s["confirm_runs"] = rep["confirmation"].value("runs_done", 0);
    rows.push_back(s);
    std::fprintf(stderr, "  case %3d: truth %-22s said %-22s rank %d\n", c.index, c.truth.c_str(),
                 s["said"].get<std::string>().c_str(), s["truth_rank"].get<int>());
  }
  // The summary against the bars.
  int n = 0, top1 = 0, top3 = 0, none_n = 0, none_ok = 0, eff_n = 0, held = 0, held_n = 0, right = 0, right_ok = 0,
      said_none_wrongly = 0, det_n = 0, det_top1 = 0, det_top3 = 0, fam1 = 0, fam3 = 0;
  for (const auto& r : rows) {
    if (r.contains("error")) continue;
    ++n;
    top1 += r["top1"].get<bool>();
    top3 += r["top3"].get<bool>();
    fam1 += r.value("top1_family", false);
    fam3 += r.value("top3_family", false);
    if (r["none_case"].get<bool>()) {
      ++none_n;
      none_ok += r["none_right"].get<bool>();
    } else {
      ++eff_n;
      said_none_wrongly += r["said"] == "none";
      if (r.value("detectable", false)) {
        ++det_n;
        det_top1 += r["top1"].get<bool>();
        det_top3 += r["top3"].get<bool>();
      }
      if (r.contains("interval_holds")) {
        ++held_n;
        held += r["interval_holds"].get<bool>();
      }
      if (r["top1"].get<bool>() && !r["failing_after"].is_null()) {
        ++right;
        right_ok += r["failing_after"].get<int>() <= 1;
      }
    }
  }
  auto frac = [](int a, int b) { return b ? nlohmann::json(static_cast<double>(a) / b) : nlohmann::json(); };
  nlohmann::json summary = {{"cases", n},
                            {"top1", frac(top1, n)},
                            {"top3", frac(top3, n)},
                            {"top1_family", frac(fam1, n)},
                            {"top3_family", frac(fam3, n)},
                            {"none_cases", none_n},
                            {"none_right", frac(none_ok, none_n)},
                            {"effect_cases", eff_n},
                            {"effect_cases_said_none", said_none_wrongly},
                            {"detectable_effect_cases", det_n},
                            {"top1_detectable", frac(det_top1, det_n)},
                            {"top3_detectable", frac(det_top3, det_n)},
                            {"interval_holds", frac(held, held_n)},
                            {"right_diagnoses_with_at_most_1_failing_after", frac(right_ok, right)}};
  // Confusion: truth (rows) against what was said (columns).
  std::vector<std::string> labels = {"none"};
  for (const Effect& e : lib.effects().effects) labels.push_back(e.name);
  std::vector<std::string> cols = labels;
  cols.push_back("unexplained");
  cols.push_back("pair");
  std::vector<std::vector<double>> m(labels.size(), std::vector<double>(cols.size(), 0.0));
  for (const auto& r : rows) {
    if (r.contains("error")) continue;
    const auto ri = std::find(labels.begin(), labels.end(), r["truth"].get<std::string>()) - labels.begin();
    std::string said = r["said"].get<std::string>();
    if (said.find('+') != std::string::npos) said = "pair";
    const auto ci = std::find(cols.begin(), cols.end(), said) - cols.begin();
    if (static_cast<std::size_t>(ri) < labels.size() && static_cast<std::size_t>(ci) < cols.size()) m[ri][ci] += 1;
  }
  nlohmann::json j = {{"summary", summary}, {"cases", rows}, {"confusion", {{"rows_truth", labels}, {"cols_said", cols}, {"counts", m}}},
                      {"library", lib.session().catalogue().path()}, {"seed", o.seed},
                      {"p_none", o.p_none >= 0 ? o.p_none : 1.0 / (lib.effects().effects.size() + 1)},
                      {"long_base_runs", slow ? slow->runs.size() : 0},
                      {"lab_duration_s", o.lab_duration > 0 ? nlohmann::json(o.lab_duration) : nlohmann::json()}};
  measure::write_json(out + "/blind.json", j);
  {
    std::ostringstream f;
    f << "case,truth,strength,weakest_detectable,said,truth_rank,top1,top3,fitted,ci_lo,ci_hi,interval_holds,failing_before,failing_after,wall_s\n";
    for (const auto& r : rows) {
      if (r.contains("error")) continue;
      auto v = [&](const char* k) { return r.contains(k) && !r[k].is_null() ? r[k].dump() : std::string(); };
      f << r["case"] << "," << r["truth"].get<std::string>() << "," << v("strength") << "," << v("weakest_detectable") << ","
        << r["said"].get<std::string>()
        << "," << r["truth_rank"] << "," << r["top1"] << "," << r["top3"] << "," << v("fitted") << ","
        << (r.contains("ci95") ? r["ci95"][0].dump() + "," + r["ci95"][1].dump() : std::string(",")) << ","
        << v("interval_holds") << "," << v("failing_before") << "," << v("failing_after") << "," << v("wall_s") << "\n";
    }
    io::write_text_atomically(out + "/cases.csv", f.str());
  }
  {
    std::ostringstream f;
    f << "truth";
    for (const auto& c : cols) f << "," << c;
    f << "\n";
    for (std::size_t i = 0; i < labels.size(); ++i) {
      f << labels[i];
      for (double x : m[i]) f << "," << x;
      f << "\n";
    }
    io::write_text_atomically(out + "/confusion.csv", f.str());
  }
  plots::matrix_plot(out + "/confusion.png", "Blind check: truth against the diagnosis (" + std::to_string(n) + " cases)",
                     "diagnosis said", "truth", labels, cols, m);
  return j;
}

}  // namespace millsim::diagnose
