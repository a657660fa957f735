#include "tandem/app/prediction_commands.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <random>
#include <sstream>

#include <fmt/format.h>

#include "tandem/app/run_folder.hpp"
#include "tandem/app/svg_plot.hpp"

namespace tandem::app {

namespace fs = std::filesystem;
using prediction::EllipsePath;
using prediction::EllipsePathParams;
using prediction::Intention;
using sim::ReachTarget;

namespace {

constexpr int kOk = 0, kFailed = 1, kBadInput = 2;

// ---------------------------------------------------------------------------------------------
// CSV helpers.

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream ss(line);
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

/// A CSV file with a header, read as numbers ("nan" allowed where `nan_ok`).
struct Table {
  std::string file;
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  std::vector<int> lines;  ///< 0-based line of each row in the file (blank lines are skipped)
  std::size_t col(const std::string& name) const {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end())
      throw ConfigError(file, name, "missing column", "a header with column '" + name + "'", 0);
    if (std::find(it + 1, header.end(), name) != header.end())
      throw ConfigError(file, name, "two columns of that name", "each column once", 0);
    return static_cast<std::size_t>(it - header.begin());
  }
};

Table read_table(const fs::path& path, bool nan_ok) {
  std::ifstream in(path);
  if (!in) throw ConfigError::file_problem(path.string(), "cannot open file");
  Table t;
  t.file = path.string();
  std::string line;
  if (!std::getline(in, line)) throw ConfigError::file_problem(t.file, "empty file");
  t.header = split_csv(line);
  int ln = 0;  // 0-based, as ConfigError expects
  while (std::getline(in, line)) {
    ++ln;
    if (line.empty()) continue;
    const auto cells = split_csv(line);
    if (cells.size() != t.header.size())
      throw ConfigError(t.file, "row", fmt::format("{} cells", cells.size()),
                        fmt::format("{} cells, as the header", t.header.size()), ln);
    std::vector<double> row(cells.size());
    for (std::size_t i = 0; i < cells.size(); ++i) {
      const std::string& c = cells[i];
      if (nan_ok && (c == "nan" || c == "NaN")) {
        row[i] = std::nan("");
        continue;
      }
      double v = 0;
      const auto [p, ec] = std::from_chars(c.data(), c.data() + c.size(), v);
      if (ec != std::errc() || p != c.data() + c.size() || !std::isfinite(v))
        throw ConfigError(t.file, t.header[i], c, "a finite number", ln);
      row[i] = v;
    }
    t.rows.push_back(std::move(row));
    t.lines.push_back(ln);
  }
  return t;
}

std::string num(double v) { return std::isfinite(v) ? fmt::format("{:.9g}", v) : "nan"; }

void write_file(const fs::path& p, const std::string& text) {
  std::ofstream out(p);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + p.string());
}

EllipsePathParams robot_path_for(std::uint64_t seed, int person) {
  std::mt19937_64 rng(seed * 1000003u + static_cast<std::uint64_t>(person));
  EllipsePathParams p;
  p.phase = std::uniform_real_distribution<double>(0.0, 2 * M_PI)(rng);
  return p;
}

int target_code(ReachTarget t) { return static_cast<int>(t); }

}  // namespace

// ---------------------------------------------------------------------------------------------
// make-reaching-data

nlohmann::json make_reaching_data(const ReachingDataOptions& o) {
  if (o.people < 1 || o.movements < 1)
    throw ConfigError("make-reaching-data", "people/movements",
                      fmt::format("{}/{}", o.people, o.movements), "at least 1 each");
  if (!(o.tempo >= 0.5 && o.tempo <= 2.0))
    throw ConfigError("make-reaching-data", "tempo", fmt::format("{}", o.tempo), "in [0.5, 2]");
  if (!(o.curvature >= 0.0 && o.curvature <= 3.0))
    throw ConfigError("make-reaching-data", "curvature", fmt::format("{}", o.curvature),
                      "in [0, 3]");
  fs::create_directories(o.out);
  sim::ReachingSceneParams scene;
  scene.tempo = o.tempo;
  scene.curvature_scale = o.curvature;
  std::string people =
      "person,robot_phase,duration_offset,duration_per_metre,asymmetry,curvature,"
      "correction_probability,grasp_offset,tracker_noise,tremor_amplitude\n";
  std::string movements =
      "person,index,target,t_start,t_end,from_x,from_y,from_z,to_x,to_y,to_z,"
      "corrected\n";
  std::string frames = "person,stamp,x,y,z,valid,true_x,true_y,true_z,movement\n";
  std::map<std::string, int> counts;
  long n_frames = 0;
  for (int i = 0; i < o.people; ++i) {
    const EllipsePathParams rp = robot_path_for(o.seed, i);
    const EllipsePath robot(rp);
    const sim::ReachingPerson p = sim::sample_person(scene, i, o.seed);
    const sim::ReachingSession s = sim::simulate_reaching(
        p, scene, [&](double t) { return robot.position(t); }, o.movements, o.seed);
    people +=
        fmt::format("{},{},{},{},{},{},{},{},{},{}\n", i, num(rp.phase), num(p.duration_offset),
                    num(p.duration_per_metre), num(p.asymmetry), num(p.curvature),
                    num(p.correction_probability), num(p.grasp_offset.norm()), num(p.tracker_noise),
                    num(p.tremor_amplitude));
    for (const auto& m : s.movements) {
      ++counts[sim::to_string(m.target)];
      movements += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{}\n", i, m.index,
                               target_code(m.target), num(m.t_start), num(m.t_end), num(m.from.x()),
                               num(m.from.y()), num(m.from.z()), num(m.to.x()), num(m.to.y()),
                               num(m.to.z()), m.corrected ? 1 : 0);
    }
    for (const auto& f : s.frames) {
      frames += fmt::format("{},{},{},{},{},{},{},{},{},{}\n", i, num(f.stamp), num(f.measured.x()),
                            num(f.measured.y()), num(f.measured.z()), f.valid ? 1 : 0,
                            num(f.truth.x()), num(f.truth.y()), num(f.truth.z()), f.movement);
      ++n_frames;
    }
  }
  nlohmann::json meta = {{"format", "tandem-reaching-data 1"},
                         {"seed", o.seed},
                         {"people", o.people},
                         {"movements_per_person", o.movements},
                         {"tempo", o.tempo},
                         {"curvature", o.curvature},
                         {"sample_period_s", scene.sample_period},
                         {"robot_path",
                          "ellipse, centre [0.55, 0, 0.30] m, radii 0.12 x 0.18 m, "
                          "period 12 s, phase per person (people.csv)"},
                         {"target_codes", {{"0", "robot"}, {"1", "object"}, {"2", "home"}}}};
  write_file(o.out / "dataset.json", meta.dump(2) + "\n");
  write_file(o.out / "people.csv", people);
  write_file(o.out / "movements.csv", movements);
  write_file(o.out / "frames.csv", frames);
  return {{"folder", o.out.string()},   {"seed", o.seed},
          {"people", o.people},         {"movements", o.people * o.movements},
          {"frames", n_frames},         {"robot", counts["robot"]},
          {"object", counts["object"]}, {"home", counts["home"]}};
}

ReachingDataset load_reaching_data(const fs::path& dir) {
  const fs::path meta_file = dir / "dataset.json";
  const std::string mf = meta_file.string();
  std::ifstream mi(meta_file);
  if (!mi) throw ConfigError::file_problem(mf, "cannot open file (not a dataset folder?)");
  std::stringstream text;
  text << mi.rdbuf();
  const std::string meta_text = text.str();
  nlohmann::json meta;
  try {
    meta = nlohmann::json::parse(meta_text);
  } catch (const nlohmann::json::parse_error& e) {
    // e.byte is 1-based; the line is what the file:line prefix needs.
    const std::size_t at = std::min<std::size_t>(e.byte == 0 ? 0 : e.byte - 1, meta_text.size());
    const int line = static_cast<int>(std::count(meta_text.begin(), meta_text.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
    throw ConfigError::file_problem(mf, std::string("not valid JSON: ") + e.what(), line);
  } catch (const nlohmann::json::exception& e) {  // e.g. out_of_range.406: a number like 1e309
    throw ConfigError::file_problem(mf, std::string("not valid JSON: ") + e.what());
  }
  // Typed look-ups only: json::value() throws its own type_error for a key of another type.
  if (!meta.is_object()) throw ConfigError(mf, "(document)", meta.dump(), "a JSON object");
  const auto format = meta.find("format");
  if (format == meta.end() || !format->is_string() ||
      format->get<std::string>() != "tandem-reaching-data 1")
    throw ConfigError(mf, "format", format == meta.end() ? "(none)" : format->dump(),
                      "\"tandem-reaching-data 1\"");
  ReachingDataset d;
  if (const auto seed = meta.find("seed"); seed != meta.end()) {
    if (!seed->is_number_unsigned())
      throw ConfigError(mf, "seed", seed->dump(), "a non-negative integer");
    d.seed = seed->get<std::uint64_t>();
  }
  // Every column is found by its header name: files with reordered or extra columns read right.
  const Table people = read_table(dir / "people.csv", false);
  const std::size_t pp = people.col("person"), c_phase = people.col("robot_phase");
  if (people.rows.empty()) throw ConfigError(people.file, "rows", "0", "at least one person", 0);
  const int n = static_cast<int>(std::min<std::size_t>(people.rows.size(), 1u << 20));
  if (people.rows.size() > static_cast<std::size_t>(n))
    throw ConfigError(people.file, "rows", std::to_string(people.rows.size()),
                      fmt::format("at most {} people", n), 0);
  d.sessions.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const auto& row = people.rows[static_cast<std::size_t>(i)];
    if (row[pp] != i)
      throw ConfigError(people.file, "person", num(row[pp]), fmt::format("{} (rows in order)", i),
                        people.lines[static_cast<std::size_t>(i)]);
    EllipsePathParams rp;
    rp.phase = row[c_phase];
    d.robot.push_back(rp);
    d.sessions[static_cast<std::size_t>(i)].person.id = i;
  }
  // An integer column of row r in [lo, hi], checked before any cast (a cast of a value out of
  // int's range is undefined behaviour).
  auto integer = [](const Table& t, std::size_t r, std::size_t c, double lo, double hi) {
    const double v = t.rows[r][c];
    if (!(v >= lo && v <= hi) || v != std::floor(v))
      throw ConfigError(t.file, t.header[c], num(v),
                        fmt::format("an integer in [{:g}, {:g}]", lo, hi), t.lines[r]);
    return static_cast<int>(v);
  };
  auto flag = [](const Table& t, std::size_t r, std::size_t c) {
    const double v = t.rows[r][c];
    if (v != 0.0 && v != 1.0)
      throw ConfigError(t.file, t.header[c], num(v), "0 or 1", t.lines[r]);
    return v == 1.0;
  };
  auto finite = [](const Table& t, std::size_t r, std::size_t c) {
    const double v = t.rows[r][c];
    if (!std::isfinite(v))
      throw ConfigError(t.file, t.header[c], num(v), "a finite number", t.lines[r]);
    return v;
  };
  auto point = [](const Table& t, std::size_t r, const std::array<std::size_t, 3>& c) {
    return Vec3(t.rows[r][c[0]], t.rows[r][c[1]], t.rows[r][c[2]]);
  };
  auto columns3 = [](const Table& t, const std::string& prefix) {
    return std::array<std::size_t, 3>{t.col(prefix + "x"), t.col(prefix + "y"),
                                      t.col(prefix + "z")};
  };
  const Table mv = read_table(dir / "movements.csv", false);
  const std::size_t mp = mv.col("person"), mt = mv.col("target"), ms = mv.col("t_start"),
                    me = mv.col("t_end"), mc = mv.col("corrected"), mi_ = mv.col("index");
  const auto mfrom = columns3(mv, "from_"), mto = columns3(mv, "to_");
  for (std::size_t r = 0; r < mv.rows.size(); ++r) {
    auto& s = d.sessions[static_cast<std::size_t>(integer(mv, r, mp, 0, n - 1))];
    sim::ReachingMovement m;
    m.index = integer(mv, r, mi_, 0, 1e9);
    if (m.index != static_cast<int>(s.movements.size()))
      throw ConfigError(mv.file, "index", num(mv.rows[r][mi_]),
                        fmt::format("{} (movements in order)", s.movements.size()),
                        mv.lines[r]);
    m.target = static_cast<ReachTarget>(integer(mv, r, mt, 0, 2));
    m.t_start = mv.rows[r][ms];
    m.t_end = mv.rows[r][me];
    m.from = point(mv, r, mfrom);
    m.to = point(mv, r, mto);
    m.corrected = flag(mv, r, mc);
    s.movements.push_back(m);
  }
  const Table fr = read_table(dir / "frames.csv", true);
  const std::size_t fp = fr.col("person"), fs_ = fr.col("stamp"), fv = fr.col("valid"),
                    fm = fr.col("movement");
  const auto fx = columns3(fr, ""), ftx = columns3(fr, "true_");
  for (std::size_t r = 0; r < fr.rows.size(); ++r) {
    auto& s = d.sessions[static_cast<std::size_t>(integer(fr, r, fp, 0, n - 1))];
    sim::ReachingFrame f;
    f.stamp = finite(fr, r, fs_);
    f.measured = point(fr, r, fx);
    f.valid = flag(fr, r, fv);
    f.truth = point(fr, r, ftx);
    f.movement = integer(fr, r, fm, -1, static_cast<double>(s.movements.size()) - 1);
    s.frames.push_back(f);
  }
  return d;
}

// ---------------------------------------------------------------------------------------------
// train-predictor

namespace {

/// Contiguous runs of valid tracker positions around each movement (dropouts, NaN and
/// out-of-order frames split a run), for the S-ANN windows; `movement_of`, if given, receives
/// the movement index of each run.
std::vector<std::vector<Vec3>> movement_tracks(const ReachingDataset& d, double period,
                                               std::vector<int>* movement_of = nullptr) {
  std::vector<std::vector<Vec3>> tracks;
  for (const auto& s : d.sessions) {
    std::size_t k = 0;
    for (const auto& m : s.movements) {
      std::vector<Vec3> cur;
      double last = -1e300;
      for (; k < s.frames.size() && s.frames[k].stamp < m.t_end + 0.2; ++k) {
        const auto& f = s.frames[k];
        if (f.stamp < m.t_start - 0.2) continue;
        const bool ok = f.valid && f.measured.allFinite() && f.stamp > last + 0.5 * period &&
                        f.stamp < last + 1.5 * period;
        if (!ok && !cur.empty()) {
          if (f.valid && f.measured.allFinite() && f.stamp > last) {
            if (movement_of) movement_of->push_back(m.index);
            tracks.push_back(std::move(cur));  // a gap: start a new run here
            cur.clear();
          } else {
            continue;  // skip a bad frame; the next good one decides
          }
        }
        if (f.valid && f.measured.allFinite() && (cur.empty() || f.stamp > last)) {
          cur.push_back(f.measured);
          last = f.stamp;
        }
      }
      if (!cur.empty()) {
        if (movement_of) movement_of->push_back(m.index);
        tracks.push_back(std::move(cur));
      }
    }
  }
  return tracks;
}

}  // namespace

prediction::SannModel load_predictor(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw ConfigError::file_problem(file.string(), "cannot open model file");
  std::stringstream ss;
  ss << in.rdbuf();
  return prediction::sann_from_text(ss.str(), file.string());
}

nlohmann::json train_predictor(const TrainPredictorOptions& o) {
  const ReachingDataset d = load_reaching_data(o.data);
  const auto tracks = movement_tracks(d, o.train.sample_period);
  prediction::TrainResult r;
  const prediction::SannModel m = prediction::train_sann(tracks, o.train, &r);
  if (o.out.has_parent_path()) fs::create_directories(o.out.parent_path());
  write_file(o.out, prediction::sann_to_text(m));
  return {{"model", o.out.string()},
          {"data", o.data.string()},
          {"people", d.sessions.size()},
          {"tracks", tracks.size()},
          {"hidden", o.train.hidden},
          {"epochs", r.epochs},
          {"train_samples", r.train_samples},
          {"validation_samples", r.validation_samples},
          {"train_rmse_m", r.train_rmse * o.train.position_scale},
          {"validation_rmse_m", r.validation_rmse * o.train.position_scale}};
}

// ---------------------------------------------------------------------------------------------
// eval-prediction

std::string PredictionSetting::name() const { return fmt::format("{}+{}", observed, predicted); }

std::vector<PredictionSetting> parse_settings(const std::string& text) {
  std::vector<PredictionSetting> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto plus = item.find('+');
    int a = -1, b = -1;
    bool ok = plus != std::string::npos;
    if (ok) {
      const auto r1 = std::from_chars(item.data(), item.data() + plus, a);
      const auto r2 = std::from_chars(item.data() + plus + 1, item.data() + item.size(), b);
      ok = r1.ec == std::errc() && r1.ptr == item.data() + plus && r2.ec == std::errc() &&
           r2.ptr == item.data() + item.size() && a >= 2 && a <= 200 && b >= 0 && b <= 100;
    }
    if (!ok)
      throw ConfigError("--settings", "setting", item,
                        "observed+predicted, e.g. 20+10 (observed 2..200, predicted 0..100)");
    out.push_back({a, b});
  }
  if (out.empty()) throw ConfigError("--settings", "settings", text, "at least one, e.g. 20+10");
  return out;
}

namespace {

struct Decision {
  int person = 0;
  int movement = -1;  // matched truth movement, −1: spurious
  prediction::PredictionOutput out;
};

struct FitPlot {
  bool have = false;
  std::vector<double> t;
  std::vector<Vec3> x;
  int observed = 0;
  Vec3 xi{Vec3::Zero()};
  double ti = 0, tf = 0, rms = 0;
  Vec3 xf{Vec3::Zero()};
  std::vector<double> truth_t;
  std::vector<Vec3> truth_x;
};

struct SettingResult {
  PredictionSetting setting;
  std::vector<Decision> decisions;
  std::vector<std::vector<int>> decided_by;  // per person, per movement: decision index or −1
  FitPlot robot_plot, object_plot;
  long invalid = 0, out_of_order = 0, dropped = 0, gap_resets = 0, adaptations = 0;
};

/// The Alg. 2 parameters of one observed + predicted setting.
prediction::IntentionParams setting_params(const prediction::IntentionParams& base,
                                           const PredictionSetting& st) {
  prediction::IntentionParams p = base;
  p.observed_points = st.observed;
  p.predicted_points = st.predicted;
  p.min_points = std::min(p.min_points, st.observed);
  return p;
}

SettingResult run_setting(const ReachingDataset& d, const PredictionSetting& st,
                          const prediction::IntentionParams& base,
                          const prediction::SannModel* model, bool want_plots) {
  SettingResult r;
  r.setting = st;
  const prediction::IntentionParams p = setting_params(base, st);
  for (std::size_t i = 0; i < d.sessions.size(); ++i) {
    const auto& s = d.sessions[i];
    const EllipsePath robot(d.robot[i]);
    prediction::IntentionPredictor pred(p, robot, st.predicted > 0 ? model : nullptr);
    std::vector<int> by(s.movements.size(), -1);
    prediction::PredictionOutput out;
    for (const auto& f : s.frames) {
      pred.update({f.stamp, f.measured, f.valid}, out);
      if (!out.decided) continue;
      Decision dec{static_cast<int>(i), -1, out};
      for (const auto& m : s.movements) {  // the movement in progress at the detected onset
        if (out.onset_time >= m.t_start - 0.4 && out.onset_time <= m.t_end &&
            by[static_cast<std::size_t>(m.index)] < 0) {
          dec.movement = m.index;
          by[static_cast<std::size_t>(m.index)] = static_cast<int>(r.decisions.size());
          break;
        }
      }
      if (want_plots && dec.movement >= 0) {
        const auto& m = s.movements[static_cast<std::size_t>(dec.movement)];
        FitPlot* fp = m.target == ReachTarget::robot    ? &r.robot_plot
                      : m.target == ReachTarget::object ? &r.object_plot
                                                        : nullptr;
        if (fp && !fp->have && out.observed == st.observed) {
          fp->have = true;
          const int n = pred.last_fit_size();
          fp->t.assign(pred.last_fit_times().begin(), pred.last_fit_times().begin() + n);
          fp->x.assign(pred.last_fit_points().begin(), pred.last_fit_points().begin() + n);
          fp->observed = out.observed;
          fp->xi = pred.last_fit_start();
          fp->ti = pred.last_fit_start_time();
          fp->tf = pred.last_fit().final_time;
          fp->xf = pred.last_fit().final_position;
          fp->rms = out.rms;
          for (const auto& g : s.frames)
            if (g.stamp >= fp->ti - 0.2 && g.stamp <= std::max(fp->tf, m.t_end) + 0.3 &&
                (fp->truth_t.empty() || g.stamp > fp->truth_t.back())) {
              fp->truth_t.push_back(g.stamp);
              fp->truth_x.push_back(g.truth);
            }
        }
      }
      r.decisions.push_back(dec);
    }
    r.decided_by.push_back(std::move(by));
    r.invalid += pred.invalid_frames();
    r.out_of_order += pred.out_of_order_frames();
    r.dropped += pred.dropped_frames();
    r.gap_resets += pred.gap_resets();
    r.adaptations += pred.adaptations();
  }
  return r;
}

nlohmann::json metrics(const ReachingDataset& d, const SettingResult& r) {
  long n = 0, decided = 0, correct = 0, misses = 0, false_alarms = 0, unsafe = 0, spurious = 0;
  long n_robot = 0, robot_decided = 0;
  double t_sum = 0, t_det_sum = 0, rms_robot = 0, rms_robot_sq = 0;
  long t_n = 0, receded = 0, receded_object = 0, homed = 0, homed_object = 0;
  std::map<std::string, std::map<std::string, long>> confusion;
  for (std::size_t i = 0; i < d.sessions.size(); ++i) {
    const auto& s = d.sessions[i];
    for (const auto& m : s.movements) {
      ++n;
      const int di = r.decided_by[i][static_cast<std::size_t>(m.index)];
      const Intention it =
          di >= 0 ? r.decisions[static_cast<std::size_t>(di)].out.intention : Intention::none;
      ++confusion[sim::to_string(m.target)][prediction::to_string(it)];
      const bool robot = m.target == ReachTarget::robot;
      n_robot += robot;
      if (di >= 0 && it != Intention::none) {
        ++decided;
        const auto& o = r.decisions[static_cast<std::size_t>(di)].out;
        t_sum += o.decision_time - m.t_start;
        t_det_sum += o.decision_time - o.detected_onset_time;
        ++t_n;
        receded += o.receded;
        receded_object += o.receded && m.target == ReachTarget::object;
        homed += o.homed;
        homed_object += o.homed && m.target == ReachTarget::object;
        if (robot) {
          ++robot_decided;
          rms_robot += o.rms;
          rms_robot_sq += o.rms * o.rms;
        }
      }
      const bool says_robot = it == Intention::approaching_robot;
      if (it != Intention::none && robot == says_robot) ++correct;
      if (robot && !says_robot) ++misses;
      if (m.target != ReachTarget::object && it == Intention::other_object) ++false_alarms;
      if (m.target == ReachTarget::object && it != Intention::other_object) ++unsafe;
    }
  }
  for (const auto& dec : r.decisions) spurious += dec.movement < 0;
  const double mean_rms = robot_decided ? rms_robot / robot_decided : std::nan("");
  const double sd_rms =
      robot_decided > 1
          ? std::sqrt(std::max(
                0.0, (rms_robot_sq - robot_decided * mean_rms * mean_rms) / (robot_decided - 1)))
          : std::nan("");
  nlohmann::json c = nlohmann::json::object();
  for (const auto& [k, v] : confusion) c[k] = v;
  return {{"setting", r.setting.name()},
          {"observed", r.setting.observed},
          {"predicted", r.setting.predicted},
          {"movements", n},
          {"decided", decided},
          {"correct", correct},
          {"accuracy", n ? static_cast<double>(correct) / n : 0.0},
          {"misses", misses},
          {"false_alarms", false_alarms},
          {"unsafe_continues", unsafe},
          {"spurious_decisions", spurious},
          {"mean_decision_time_after_onset_s", t_n ? t_sum / t_n : std::nan("")},
          {"mean_decision_time_after_detected_onset_s", t_n ? t_det_sum / t_n : std::nan("")},
          {"mean_detection_delay_s", t_n ? (t_sum - t_det_sum) / t_n : std::nan("")},
          {"receded_to_ignore", receded},
          {"receded_to_ignore_object", receded_object},
          {"homed_to_ignore", homed},
          {"homed_to_ignore_object", homed_object},
          {"robot_movements", n_robot},
          {"mean_rms_robot_m", mean_rms},
          {"std_rms_robot_m", sd_rms},
          {"confusion", c},
          {"invalid_frames", r.invalid},
          {"out_of_order_frames", r.out_of_order},
          {"dropped_frames", r.dropped},
          {"gap_resets", r.gap_resets},
          {"adaptations", r.adaptations}};
}

std::vector<PlotSpec> fit_plots(const FitPlot& fp, const std::string& what) {
  std::vector<PlotSpec> out;
  const char* axes[] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    PlotSpec p;
    p.title = fmt::format("{}: {}-direction (RMS {:.3f} m, t_f {:.2f} s after onset)", what,
                          axes[a], fp.rms, fp.tf - fp.ti);
    p.x_label = "time after onset [s]";
    p.y_label = fmt::format("{} [m]", axes[a]);
    Series obs{"tracked points", {}, {}}, pred{"S-ANN predicted points", {}, {}},
        mj{"minimum-jerk fit", {}, {}}, tr{"true hand path", {}, {}};
    for (std::size_t k = 0; k < fp.t.size(); ++k) {
      Series& s = static_cast<int>(k) < fp.observed ? obs : pred;
      s.x.push_back(fp.t[k] - fp.ti);
      s.y.push_back(fp.x[k][a]);
    }
    for (double t = fp.ti; t <= std::max(fp.tf, fp.t.empty() ? fp.ti : fp.t.back()) + 1e-9;
         t += 1.0 / 90.0) {
      mj.x.push_back(t - fp.ti);
      mj.y.push_back(prediction::minimum_jerk_position(fp.xi, fp.xf, fp.ti, fp.tf, t)[a]);
    }
    for (std::size_t k = 0; k < fp.truth_t.size(); ++k) {
      tr.x.push_back(fp.truth_t[k] - fp.ti);
      tr.y.push_back(fp.truth_x[k][a]);
    }
    p.series = {tr, obs, pred, mj};
    out.push_back(std::move(p));
  }
  return out;
}

/// A reference for the adapted error on each person's later half: the output layer fitted in
/// hindsight to all windows of their first half, by least squares pulled towards the offline
/// layer with weight 1/f0 (what RLS-PAA with λ1 = 1 holds after the first half; it then keeps
/// learning, so it can do better).
double hindsight_later_half_rmse(const ReachingDataset& d, const prediction::SannModel& model,
                                 const prediction::RlsPaaParams& rls) {
  prediction::RlsPaaParams off = rls;
  off.enabled = false;
  const prediction::SemiAdaptiveNet net(model, off);
  const int N = net.past_points(), M = net.future_points(), nf = net.feature_size();
  const double scale = model.position_scale;
  double se = 0.0;
  long cnt = 0;
  VecX phi(nf), chi(3 * M);
  for (const auto& session : d.sessions) {
    ReachingDataset one;
    one.sessions = {session};
    std::vector<int> movement_of;
    const auto tracks = movement_tracks(one, model.sample_period, &movement_of);
    const int half = static_cast<int>(session.movements.size()) / 2;
    MatX A = MatX::Identity(nf, nf) / rls.initial_gain;
    MatX B = net.output_layer() / rls.initial_gain;
    for (int pass = 0; pass < 2; ++pass) {
      const MatX W = pass == 1 ? MatX(A.ldlt().solve(B)) : MatX();
      for (std::size_t t = 0; t < tracks.size(); ++t) {
        if ((movement_of[t] >= half) != (pass == 1)) continue;
        const auto& tr = tracks[t];
        for (int k = N - 1; k + M < static_cast<int>(tr.size()); ++k) {
          net.features(&tr[static_cast<std::size_t>(k - N + 1)], phi);
          for (int q = 0; q < M; ++q)
            chi.segment<3>(3 * q) =
                (tr[static_cast<std::size_t>(k + 1 + q)] - tr[static_cast<std::size_t>(k)]) / scale;
          if (pass == 0) {
            A.noalias() += phi * phi.transpose();
            B.noalias() += phi * chi.transpose();
            continue;
          }
          const VecX e = chi - W.transpose() * phi;
          for (int q = 0; q < M; ++q) se += e.segment<3>(3 * q).squaredNorm() * scale * scale;
          cnt += M;
        }
      }
    }
  }
  return cnt ? std::sqrt(se / cnt) : std::nan("");
}

/// Prediction error of the S-ANN alone over every tracked movement, offline vs adapted by
/// RLS-PAA (one person at a time: the adaptation carries over their movements; with
/// between_movements a track's steps are applied after it), over all movements and over the
/// later half of each person's movements, once the adaptation has seen the first half.
nlohmann::json sann_error(const ReachingDataset& d, const prediction::SannModel& model,
                          const prediction::RlsPaaParams& rls) {
  double se[2][2] = {{0, 0}, {0, 0}};  // [offline, adapted][all, later half]
  long cnt[2][2] = {{0, 0}, {0, 0}};
  for (int mode = 0; mode < 2; ++mode) {
    prediction::RlsPaaParams rp = rls;
    rp.enabled = mode == 1;
    for (std::size_t i = 0; i < d.sessions.size(); ++i) {
      ReachingDataset one;
      one.sessions = {d.sessions[i]};
      std::vector<int> movement_of;
      const auto tracks = movement_tracks(one, model.sample_period, &movement_of);
      const int half = static_cast<int>(d.sessions[i].movements.size()) / 2;
      prediction::SemiAdaptiveNet net(model, rp);
      const int N = net.past_points(), M = net.future_points();
      std::vector<Vec3> fut(static_cast<std::size_t>(M));
      for (std::size_t t = 0; t < tracks.size(); ++t) {
        const auto& tr = tracks[t];
        const int n = static_cast<int>(tr.size());
        const bool later = movement_of[t] >= half;
        std::vector<VecX> phi(tr.size(), VecX::Zero(net.feature_size()));
        auto adapt = [&](int j) {  // the prediction made at j, complete at j + M
          net.adapt(phi[static_cast<std::size_t>(j)], tr[static_cast<std::size_t>(j)],
                    &tr[static_cast<std::size_t>(j + 1)]);
        };
        for (int k = N - 1; k < n; ++k) {
          net.features(&tr[static_cast<std::size_t>(k - N + 1)], phi[static_cast<std::size_t>(k)]);
          if (!rp.between_movements && k - M >= N - 1) adapt(k - M);
          if (k + M >= n) continue;
          net.predict(phi[static_cast<std::size_t>(k)], tr[static_cast<std::size_t>(k)],
                      fut.data());
          for (int q = 0; q < M; ++q) {
            const double e =
                (fut[static_cast<std::size_t>(q)] - tr[static_cast<std::size_t>(k + 1 + q)])
                    .squaredNorm();
            se[mode][0] += e;
            ++cnt[mode][0];
            if (later) {
              se[mode][1] += e;
              ++cnt[mode][1];
            }
          }
        }
        if (rp.between_movements)
          for (int j = N - 1; j + M < n; ++j) adapt(j);
      }
    }
  }
  auto rmse = [&](int mode, int part) {
    return cnt[mode][part] ? std::sqrt(se[mode][part] / cnt[mode][part]) : std::nan("");
  };
  return {{"offline_rmse_m", rmse(0, 0)},
          {"adapted_rmse_m", rmse(1, 0)},
          {"offline_later_half_rmse_m", rmse(0, 1)},
          {"adapted_later_half_rmse_m", rmse(1, 1)},
          {"hindsight_later_half_rmse_m", hindsight_later_half_rmse(d, model, rls)},
          {"adaptation_timing", rls.between_movements ? "between movements" : "during movements"},
          {"points", cnt[0][0]}};
}

}  // namespace

nlohmann::json eval_prediction(const EvalPredictionOptions& o) {
  const auto settings = parse_settings(o.settings);
  const ReachingDataset d = load_reaching_data(o.data);
  std::optional<prediction::SannModel> model;
  const bool need_model = std::any_of(settings.begin(), settings.end(),
                                      [](const PredictionSetting& s) { return s.predicted > 0; });
  if (need_model) {
    if (o.model.empty())
      throw ConfigError(
          "--model", "model", "(none)",
          "a model file from `tandem train-predictor` when a setting predicts points");
    model = load_predictor(o.model);
  }
  // Every setting's parameters (and their fit to the network) are checked before the run
  // folder is made: bad input writes nothing (the predictor's constructor throws ConfigError).
  {
    const EllipsePath probe(prediction::EllipsePathParams{});
    for (const auto& st : settings) {
      const prediction::IntentionPredictor check(setting_params(o.params, st), probe,
                                                 st.predicted > 0 ? &*model : nullptr);
    }
  }
  const fs::path folder = make_run_folder(o.runs_root, "eval-prediction");
  nlohmann::json results = nlohmann::json::array();
  PlotSpec acc;
  acc.title = "Alg. 2: accuracy against decision time (observed + predicted points)";
  acc.x_label = "mean decision time after the true onset [s]";
  acc.y_label = "correct [%]";
  std::vector<std::pair<double, double>> pts;
  std::string csv =
      "setting,person,movement,target,intention,onset_time,detected_onset_time,decision_time,"
      "t_start,decision_after_onset,decision_after_detected_onset,rms,final_time,observed,"
      "predicted,start_distance,receding,receded,home_rms,homed\n";
  for (const auto& st : settings) {
    const bool plots = st.observed == 20 && st.predicted == 10;
    const SettingResult r = run_setting(d, st, o.params, model ? &*model : nullptr, plots);
    nlohmann::json m = metrics(d, r);
    results.push_back(m);
    pts.emplace_back(m["mean_decision_time_after_onset_s"].get<double>(),
                     100.0 * m["accuracy"].get<double>());
    Series one{
        st.name(), {pts.back().first, pts.back().first}, {pts.back().second, pts.back().second}};
    acc.series.push_back(one);
    for (const auto& dec : r.decisions) {
      const auto& s = d.sessions[static_cast<std::size_t>(dec.person)];
      const sim::ReachingMovement* mv =
          dec.movement >= 0 ? &s.movements[static_cast<std::size_t>(dec.movement)] : nullptr;
      csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", st.name(),
                         dec.person, dec.movement, mv ? sim::to_string(mv->target) : "none",
                         prediction::to_string(dec.out.intention), num(dec.out.onset_time),
                         num(dec.out.detected_onset_time), num(dec.out.decision_time),
                         mv ? num(mv->t_start) : "nan",
                         mv ? num(dec.out.decision_time - mv->t_start) : "nan",
                         num(dec.out.decision_time - dec.out.detected_onset_time), num(dec.out.rms),
                         num(dec.out.final_time), dec.out.observed, dec.out.predicted,
                         num(dec.out.start_distance), num(dec.out.receding),
                         dec.out.receded ? 1 : 0, num(dec.out.home_rms), dec.out.homed ? 1 : 0);
    }
    if (plots && r.robot_plot.have)
      write_svg(
          folder / "fit_robot.svg",
          render_svg_stack(fit_plots(r.robot_plot, "towards the end-effector (cf. fig. 5.3)")));
    if (plots && r.object_plot.have)
      write_svg(
          folder / "fit_object.svg",
          render_svg_stack(fit_plots(r.object_plot, "towards another object (cf. fig. 5.4)")));
  }
  std::sort(pts.begin(), pts.end());
  Series line{"trade-off", {}, {}};
  for (const auto& [x, y] : pts) {
    line.x.push_back(x);
    line.y.push_back(y);
  }
  acc.series.insert(acc.series.begin(), line);
  write_svg(folder / "accuracy_vs_decision_time.svg", render_svg_plot(acc));
  write_file(folder / "decisions.csv", csv);
  // Best setting: the fastest that still reaches 95 %.
  nlohmann::json best = nullptr;
  for (const auto& m : results)
    if (m["accuracy"].get<double>() >= 0.95 &&
        (best.is_null() || m["mean_decision_time_after_onset_s"].get<double>() <
                               best["mean_decision_time_after_onset_s"].get<double>()))
      best = m;
  nlohmann::json summary = {
      {"folder", folder.string()},
      {"data", o.data.string()},
      {"model", o.model.string()},
      {"people", d.sessions.size()},
      {"settings", results},
      {"best_setting_at_95", best.is_null() ? nlohmann::json(nullptr) : best["setting"]}};
  if (model) summary["sann_prediction_error"] = sann_error(d, *model, o.params.adaptation);
  write_file(folder / "summary.json", summary.dump(2) + "\n");
  return summary;
}

// ---------------------------------------------------------------------------------------------
// CLI wiring

namespace {

struct Cli {
  CLI::App* make = nullptr;
  CLI::App* train = nullptr;
  CLI::App* eval = nullptr;
  bool json_make = false, json_train = false, json_eval = false;
  ReachingDataOptions data;
  TrainPredictorOptions tr;
  EvalPredictionOptions ev;
  std::vector<int> hidden{64};
  double lambda1 = prediction::RlsPaaParams{}.lambda1;
  double lambda2 = prediction::RlsPaaParams{}.lambda2;
  double gain = prediction::RlsPaaParams{}.initial_gain;
  bool no_adapt = false;
  bool adapt_during = false;
};
Cli& cli_state() {
  static Cli c;
  return c;
}

void print_eval_table(const nlohmann::json& s) {
  // Decision time: after the true onset, and after the detected onset (speed above the start
  // threshold; the thesis's count).
  std::cout << fmt::format("{:<8} {:>9} {:>8} {:>7} {:>7} {:>7} {:>10} {:>10} {:>11}\n", "setting",
                           "accuracy", "decided", "misses", "false", "unsafe", "t true [s]",
                           "t det [s]", "RMS rob [m]");
  for (const auto& m : s["settings"])
    std::cout << fmt::format(
        "{:<8} {:>8.1f}% {:>8} {:>7} {:>7} {:>7} {:>10.3f} {:>10.3f} {:>11.3f}\n",
        m["setting"].get<std::string>(), 100 * m["accuracy"].get<double>(),
        m["decided"].get<long>(), m["misses"].get<long>(), m["false_alarms"].get<long>(),
        m["unsafe_continues"].get<long>(), m["mean_decision_time_after_onset_s"].get<double>(),
        m["mean_decision_time_after_detected_onset_s"].get<double>(),
        m["mean_rms_robot_m"].get<double>());
  if (s.contains("sann_prediction_error")) {
    const auto& e = s["sann_prediction_error"];
    std::cout << fmt::format(
        "S-ANN prediction RMSE: offline {:.4f} m, adapted {:.4f} m; later half of each "
        "person's movements: {:.4f} m, {:.4f} m (adapted {}; output layer fitted in hindsight "
        "to the first half: {:.4f} m)\n",
        e["offline_rmse_m"].get<double>(), e["adapted_rmse_m"].get<double>(),
        e["offline_later_half_rmse_m"].get<double>(), e["adapted_later_half_rmse_m"].get<double>(),
        e["adaptation_timing"].get<std::string>(), e["hindsight_later_half_rmse_m"].get<double>());
  }
  std::cout << "best setting at >= 95 %: "
            << (s["best_setting_at_95"].is_null() ? "none"
                                                  : s["best_setting_at_95"].get<std::string>())
            << "\nrun folder: " << s["folder"].get<std::string>() << "\n";
}

}  // namespace

void add_prediction_commands(CLI::App& cli) {
  Cli& c = cli_state();
  c.make = cli.add_subcommand(
      "make-reaching-data",
      "simulate operators reaching for the moving robot tool, for objects on the table and back\n"
      "(thesis ch. 5), seen by a 30 Hz tracker with noise and dropouts; write a dataset folder");
  c.make->add_option("--out", c.data.out, "dataset folder to write")->capture_default_str();
  c.make->add_option("--seed", c.data.seed, "seed (people and movements)")->capture_default_str();
  c.make->add_option("--people", c.data.people, "number of people")
      ->capture_default_str()
      ->check(CLI::Range(1, 10000));
  c.make->add_option("--movements", c.data.movements, "movements per person")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  c.make
      ->add_option(
          "--tempo", c.data.tempo,
          "duration factor of the whole population (1: the default people; 1.3: 30 % slower,\n"
          "e.g. to test a predictor trained on other people)")
      ->capture_default_str()
      ->check(CLI::Range(0.5, 2.0));
  c.make
      ->add_option("--curvature", c.data.curvature,
                   "arc factor of the whole population (1: the default people, arcs 0-10 % of the\n"
                   "distance; 3: 0-30 %, people whose paths bow more than the training people's)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 3.0));
  c.make->add_flag("--json", c.json_make, "print one JSON object on stdout");

  c.train = cli.add_subcommand(
      "train-predictor",
      "train the S-ANN hand-motion predictor (3 past -> 10 future points, ReLU MLP, Adam) on a\n"
      "dataset from make-reaching-data and write the model file");
  c.train->add_option("data", c.tr.data, "dataset folder")->required();
  c.train->add_option("--out", c.tr.out, "model file to write")->capture_default_str();
  c.train->add_option("--hidden", c.hidden, "hidden layer widths")->capture_default_str();
  c.train->add_option("--epochs", c.tr.train.train.epochs, "training epochs")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  c.train->add_option("--batch", c.tr.train.train.batch_size, "mini-batch size")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  c.train->add_option("--learning-rate", c.tr.train.train.learning_rate, "Adam step size")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  c.train->add_option("--seed", c.tr.train.train.seed, "initialisation and shuffling seed")
      ->capture_default_str();
  c.train->add_flag("--json", c.json_train, "print one JSON object on stdout");

  c.eval = cli.add_subcommand(
      "eval-prediction",
      "run the intention prediction (thesis Alg. 2) on a dataset for several observed+predicted\n"
      "settings: accuracy, misses, false alarms, decision time after onset, fit plots");
  c.eval->add_option("data", c.ev.data, "dataset folder (use other seeds than for training)")
      ->required();
  c.eval->add_option("--model", c.ev.model, "S-ANN model file from train-predictor");
  c.eval->add_option("--settings", c.ev.settings, "observed+predicted settings, comma-separated")
      ->capture_default_str();
  c.eval->add_option("--out", c.ev.runs_root, "folder under which the run folder is created")
      ->capture_default_str();
  c.eval
      ->add_option("--approach-threshold", c.ev.params.approach_threshold,
                   "RMS below which the hand approaches the robot, m")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  c.eval
      ->add_option("--ignore-threshold", c.ev.params.ignore_threshold,
                   "RMS above which the movement is ignored, m")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  c.eval->add_option("--lambda1", c.lambda1, "RLS-PAA forgetting factor")
      ->capture_default_str()
      ->check(CLI::Range(1e-6, 1.0));
  c.eval->add_option("--lambda2", c.lambda2, "RLS-PAA gain weight")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 2.0));
  c.eval->add_option("--initial-gain", c.gain, "RLS-PAA F0 = f0 I")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  c.eval->add_flag("--no-adapt", c.no_adapt, "use the offline network only (no RLS-PAA)");
  c.eval->add_flag("--adapt-during-movements", c.adapt_during,
                   "apply each RLS-PAA step as soon as its points have arrived, inside the\n"
                   "movement (the thesis, table 5.1); default: after the movement has ended");
  c.eval
      ->add_option("--start-speed", c.ev.params.segmentation.start_speed,
                   "movement start threshold, m/s")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  c.eval
      ->add_option("--stop-speed", c.ev.params.segmentation.stop_speed,
                   "movement stop threshold, m/s")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  c.eval
      ->add_option("--onset-speed", c.ev.params.segmentation.onset_speed,
                   "onset backtracking goes on while the speed is above this, m/s")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  c.eval
      ->add_option(
          "--max-backtrack", c.ev.params.segmentation.max_backtrack,
          "most samples the onset is moved back (0: the thesis's plain delay compensation)")
      ->capture_default_str()
      ->check(CLI::Range(0, 60));
  c.eval
      ->add_option("--receding-rule", c.ev.params.receding_rule,
                   "not in the thesis: 'other object' -> 'ignore' when the hand moves away from "
                   "the end-effector (true/false)")
      ->capture_default_str();
  c.eval
      ->add_option("--receding-margin", c.ev.params.receding_margin,
                   "growth of the hand to end-effector distance for the receding rule, m")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  c.eval
      ->add_option("--receding-start-radius", c.ev.params.receding_start_radius,
                   "the receding rule only applies to movements starting this close to the "
                   "end-effector, m")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  c.eval
      ->add_option("--home-rule", c.ev.params.home_rule,
                   "not in the thesis: 'other object' -> 'ignore' when the hand goes back to where "
                   "it rests most, learnt from the stream (true/false)")
      ->capture_default_str();
  c.eval
      ->add_option("--home-threshold", c.ev.params.home_threshold,
                   "RMS of the fit to the learnt home below which a movement is going home, m")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  c.eval->add_flag("--json", c.json_eval, "print one JSON object on stdout");
}

std::optional<int> run_prediction_command() {
  Cli& c = cli_state();
  if (c.make && *c.make) {
    const auto j = make_reaching_data(c.data);
    if (c.json_make)
      std::cout << j.dump() << std::endl;
    else
      std::cout << fmt::format(
          "wrote {}: {} people, {} movements ({} to the robot, {} to objects, "
          "{} back home), {} frames\n",
          j["folder"].get<std::string>(), j["people"].get<int>(), j["movements"].get<int>(),
          j["robot"].get<int>(), j["object"].get<int>(), j["home"].get<int>(),
          j["frames"].get<long>());
    return kOk;
  }
  if (c.train && *c.train) {
    c.tr.train.hidden = c.hidden;
    for (int h : c.hidden)
      if (h < 1 || h > prediction::kMaxLayerWidth)
        throw ConfigError("--hidden", "hidden", std::to_string(h),
                          fmt::format("widths in [1, {}]", prediction::kMaxLayerWidth));
    const auto j = train_predictor(c.tr);
    if (c.json_train)
      std::cout << j.dump() << std::endl;
    else
      std::cout << fmt::format(
          "trained on {} tracks ({} windows): RMSE train {:.4f} m, "
          "validation {:.4f} m\nmodel: {}\n",
          j["tracks"].get<long>(), j["train_samples"].get<long>(), j["train_rmse_m"].get<double>(),
          j["validation_rmse_m"].get<double>(), j["model"].get<std::string>());
    return kOk;
  }
  if (c.eval && *c.eval) {
    c.ev.params.adaptation.lambda1 = c.lambda1;
    c.ev.params.adaptation.lambda2 = c.lambda2;
    c.ev.params.adaptation.initial_gain = c.gain;
    c.ev.params.adaptation.enabled = !c.no_adapt;
    c.ev.params.adaptation.between_movements = !c.adapt_during;
    if (c.ev.params.approach_threshold >= c.ev.params.ignore_threshold)
      throw ConfigError("--ignore-threshold", "ignore_threshold",
                        std::to_string(c.ev.params.ignore_threshold),
                        "greater than --approach-threshold");
    const auto s = eval_prediction(c.ev);
    if (c.json_eval)
      std::cout << s.dump() << std::endl;
    else
      print_eval_table(s);
    return kOk;
  }
  (void)kFailed;
  (void)kBadInput;
  return std::nullopt;
}

}  // namespace tandem::app
