#include "io/run_writer.hpp"

#include <signal.h>
#include <unistd.h>

#include <cerrno>

#include <cstdio>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <vector>

#include "dynamics/energy.hpp"
#include "io/h5file.hpp"

namespace millsim::io {

namespace {
// Rows per chunk (upper bounds; h5file keeps a chunk within 4 MiB). Large
// chunks compress better; docs/output-format.md gives the measured sizes.
constexpr std::size_t kBodyChunkRows = 256;
constexpr std::size_t kProbeChunkRows = 4096;
}  // namespace

struct RunWriter::Impl final : InstrumentSink {
  H5Writer file;
  InstrumentBank bank;
  struct Sensors {
    Series *gyro_t = nullptr, *gyro_clean = nullptr, *gyro = nullptr;
    Series *acc_t = nullptr, *acc_clean = nullptr, *acc = nullptr;
    Series *temp_t = nullptr, *temp = nullptr, *heat = nullptr;
    Series *cam_t = nullptr, *cam = nullptr;
  };
  std::vector<Sensors> sensors;

  void gyro(int k, double t, const Vec3& clean, const Vec3& measured) override {
    sensors[k].gyro_t->append(&t);
    sensors[k].gyro_clean->append(clean.data());
    sensors[k].gyro->append(measured.data());
  }
  void accel(int k, double t, const Vec3 clean[2], const Vec3 measured[2]) override {
    const double c[6] = {clean[0].x(), clean[0].y(), clean[0].z(), clean[1].x(), clean[1].y(), clean[1].z()};
    const double v[6] = {measured[0].x(), measured[0].y(), measured[0].z(),
                         measured[1].x(), measured[1].y(), measured[1].z()};
    sensors[k].acc_t->append(&t);
    sensors[k].acc_clean->append(c);
    sensors[k].acc->append(v);
  }
  void temperature(int k, double t, double kelvin, double heat_in) override {
    sensors[k].temp_t->append(&t);
    sensors[k].temp->append(&kelvin);
    sensors[k].heat->append(&heat_in);
  }
  void camera(int k, double t, double x, double y) override {
    const double p[2] = {x, y};
    sensors[k].cam_t->append(&t);
    sensors[k].cam->append(p);
  }

  std::size_t n;
  std::int64_t charge_stride = 1;  // output samples per charge sample
  std::int64_t outputs = 0;        // output samples written so far
  Series *time, *charge_time = nullptr, *pos = nullptr, *quat = nullptr, *vel = nullptr, *omega = nullptr;
  Series *mill_angle, *mill_omega, *mill_torque, *mill_torque_now, *contacts;
  Series *ek, *ekt, *ekr, *ep, *eel, *win, *dis, *dis_n, *dis_t, *dis_r, *dis_torque, *integrator;
  std::vector<Series*> part_torque, part_force;  // per mill part, in /mill/parts order
  struct Probe {
    int body;
    Series *time, *pos, *quat, *vel, *omega, *omega_body;
  };
  std::vector<Probe> probes;
  std::vector<double> row;

  Impl(const std::string& path, const MillModel& m) : file(path), bank(m), n(m.bodies.size()) {
    std::vector<std::string> names, shapes, materials;
    std::vector<double> mass, inertia, radius, length, instrumented;
    for (const auto& b : m.bodies) {
      names.push_back(b.name.empty() ? "charge" : b.name);
      shapes.push_back(b.shape == Shape::Sphere ? "sphere" : b.shape == Shape::Cylinder ? "cylinder" : "hull");
      materials.push_back(m.materials[b.material]);
      mass.push_back(b.mass);
      radius.push_back(b.radius);
      length.push_back(b.length);
      instrumented.push_back(b.instrumented ? 1 : 0);
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) inertia.push_back(b.inertia(r, c));
    }
    file.write_strings("/bodies/name", names);
    file.write_strings("/bodies/shape", shapes);
    file.write_strings("/bodies/material", materials);
    file.write("/bodies/mass", mass, {n});
    file.write("/bodies/radius", radius, {n});
    file.write("/bodies/length", length, {n});
    file.write("/bodies/instrumented", instrumented, {n});
    file.write("/bodies/inertia", inertia, {n, 3, 3});
    std::vector<std::string> parts;
    for (const auto& p : m.parts) parts.push_back(p.name);
    if (!parts.empty()) file.write_strings("/mill/parts", parts);
    write_part_meshes(m);
    file.write("/mill/radius", {m.mill_radius}, {});
    file.write("/mill/length", {m.mill_length}, {});
    file.set_attr("/mill", "lifters", static_cast<std::int64_t>(m.lifters));
    file.set_attr("/mill", "speed_percent_critical",
                  m.mill_radius > 0 ? 100 * m.drive.omega / std::sqrt(m.gravity.norm() / m.mill_radius) : 0.0);
    file.set_attr("/mill", "omega_steady", m.drive.omega);
    file.set_attr("/mill", "ramp_time", m.drive.ramp_time);

    file.set_attr("/", "program", std::string("millsim"));
    file.set_attr("/", "version", std::string(MILLSIM_VERSION));
    file.set_attr("/", "scene", m.resolved_scene);
    // Absolute, so tools reading the run (render) find the meshes from any folder.
    file.set_attr("/", "scene_path", m.scene_path.empty() ? std::string() : std::filesystem::absolute(m.scene_path).string());
    file.set_attr("/", "seed", static_cast<std::int64_t>(m.seed));
    file.set_attr("/", "threads", static_cast<std::int64_t>(m.threads));
    file.set_attr("/", "planar", static_cast<std::int64_t>(m.planar ? 1 : 0));
    file.set_attr("/", "dt", m.dt);
    file.set_attr("/", "contact_time", m.contact_time);
    file.set_attr("/", "settle_time", m.settle_time);
    file.set_attr("/", "measure_from", m.measure_from);
    file.set_attr("/", "output_rate", 1.0 / (output_stride(m) * m.dt));
    file.set_attr("/", "instrumented_rate", 1.0 / (instrumented_stride(m) * m.dt));
    const bool full = m.output.charge == ChargeOutput::Full;
    charge_stride = full ? std::max<std::int64_t>(1, std::llround(m.output.rate / m.output.charge_rate)) : 0;
    file.set_attr("/", "charge", std::string(full ? "full" : "none"));
    file.set_attr("/", "charge_rate", full ? 1.0 / (charge_stride * output_stride(m) * m.dt) : 0.0);
    file.set_attr("/", "charge_stride", charge_stride);
    const bool f32 = m.output.precision == OutputPrecision::Float32;
    file.set_attr("/", "precision", std::string(f32 ? "float32" : "float64"));
    file.set_attr("/", "gravity_y", m.gravity.y());
    file.set_attr("/", "contact_law", m.law->names().normal + "/" + m.law->names().tangential + "/" +
                                          m.law->names().torque + "/" + m.law->names().rolling);

    time = &file.series("/time", {});
    if (full) {
      const SeriesLayout per_body = body_layout(f32);
      charge_time = &file.series("/bodies/time", {});
      pos = &file.series("/bodies/position", {n, 3}, per_body);
      quat = &file.series("/bodies/orientation", {n, 4}, per_body);
      vel = &file.series("/bodies/velocity", {n, 3}, per_body);
      omega = &file.series("/bodies/angular_velocity", {n, 3}, per_body);
    }
    mill_angle = &file.series("/mill/angle", {});
    mill_omega = &file.series("/mill/omega", {});
    mill_torque = &file.series("/mill/torque", {});
    mill_torque_now = &file.series("/mill/torque_instant", {});
    for (const auto& p : m.parts) {
      part_torque.push_back(&file.series("/mill/part_loads/" + p.name + "/torque", {}));
      part_force.push_back(&file.series("/mill/part_loads/" + p.name + "/force", {3}));
    }
    contacts = &file.series("/contacts/count", {});
    ek = &file.series("/energy/kinetic", {});
    ekt = &file.series("/energy/kinetic_translational", {});
    ekr = &file.series("/energy/kinetic_rotational", {});
    ep = &file.series("/energy/potential", {});
    eel = &file.series("/energy/elastic", {});
    win = &file.series("/energy/work_in", {});
    dis = &file.series("/energy/dissipated", {});
    dis_n = &file.series("/energy/dissipated_normal", {});
    dis_t = &file.series("/energy/dissipated_tangential", {});
    dis_r = &file.series("/energy/dissipated_rolling", {});
    dis_torque = &file.series("/energy/dissipated_torque_model", {});
    integrator = &file.series("/energy/integrator", {});
    for (const InstrumentSpec& spec : m.instruments) {
      const std::string g = "/instruments/" + m.bodies[spec.body].name;
      file.set_attr(g, "body_index", static_cast<std::int64_t>(spec.body));
      Sensors k;
      SeriesLayout fast;  // kHz sensors: long chunks compress better
      fast.chunk_rows = kProbeChunkRows;
      if (spec.gyro) {
        file.set_attr(g + "/gyro", "rate", 1.0 / (std::max<std::int64_t>(1, std::llround(1.0 / (spec.gyro->rate * m.dt))) * m.dt));
        file.set_attr(g + "/gyro", "noise_sd", spec.gyro->noise ? spec.gyro->noise_sd : 0.0);
        file.set_attr(g + "/gyro", "range", spec.gyro->saturate ? spec.gyro->range : 0.0);
        k.gyro_t = &file.series(g + "/gyro/time", {}, fast);
        k.gyro = &file.series(g + "/gyro/measured", {3}, fast);
        k.gyro_clean = &file.series(g + "/gyro/clean", {3}, fast);
      }
      if (spec.accel) {
        file.write(g + "/accelerometers/offsets", {spec.accel->offsets[0].x(), spec.accel->offsets[0].y(),
                                                   spec.accel->offsets[0].z(), spec.accel->offsets[1].x(),
                                                   spec.accel->offsets[1].y(), spec.accel->offsets[1].z()}, {2, 3});
        k.acc_t = &file.series(g + "/accelerometers/time", {}, fast);
        k.acc = &file.series(g + "/accelerometers/measured", {2, 3}, fast);
        k.acc_clean = &file.series(g + "/accelerometers/clean", {2, 3}, fast);
      }
      if (spec.thermal) {
        k.temp_t = &file.series(g + "/temperature/time", {}, fast);
        k.temp = &file.series(g + "/temperature/kelvin", {}, fast);
        k.heat = &file.series(g + "/temperature/heat_in", {}, fast);
      }
      if (spec.camera) {
        k.cam_t = &file.series(g + "/camera/time", {}, fast);
        k.cam = &file.series(g + "/camera/position", {2}, fast);
      }
      sensors.push_back(k);
    }
    for (int i = m.charge_count; i < m.body_count(); ++i) {
      const std::string g = "/instrumented/" + m.bodies[i].name;
      file.set_attr(g, "body_index", static_cast<std::int64_t>(i));
      SeriesLayout probe;
      probe.chunk_rows = kProbeChunkRows;
      probe.float32 = f32;
      SeriesLayout probe_time = probe;
      probe_time.float32 = false;  // float32 would merge samples 1 ms apart after ~8 s
      probes.push_back(Probe{i, &file.series(g + "/time", {}, probe_time), &file.series(g + "/position", {3}, probe),
                             &file.series(g + "/orientation", {4}, probe), &file.series(g + "/velocity", {3}, probe),
                             &file.series(g + "/angular_velocity", {3}, probe),
                             &file.series(g + "/angular_velocity_body", {3}, probe)});
    }
  }

  // Chunks of whole rows: a reader of one time sample (render, XDMF) touches
  // one chunk per series.
  SeriesLayout body_layout(bool f32) const {
    SeriesLayout l;
    l.chunk_rows = kBodyChunkRows;
    l.float32 = f32;
    return l;
  }

  // In the mill frame (the mill angle rotates them about +z): what a viewer
  // of the run needs without the scene's mesh files.
  void write_part_meshes(const MillModel& m) {
    for (const MeshPart& p : m.parts) {
      const std::string g = "/mill/parts_mesh/" + p.name;
      std::vector<double> v;
      for (const Vec3& x : p.mesh.vertices) v.insert(v.end(), {x.x(), x.y(), x.z()});
      std::vector<std::int64_t> t;
      for (const auto& f : p.mesh.triangles) t.insert(t.end(), {f[0], f[1], f[2]});
      file.write(g + "/vertices", v, {p.mesh.vertices.size(), 3});
      file.write_ints(g + "/triangles", t, {p.mesh.triangles.size(), 3});
    }
  }
};

namespace {

// Orientation of the body frame (the frame the inertia tensor is given in), w x y z.
Quat body_orientation(const BodyModel& b, const Quat& q_principal) {
  return (q_principal * Quat(b.R_bp).conjugate()).normalized();
}

void put(Series* s, double v) { s->append(&v); }

}  // namespace

namespace {
// A run killed with SIGKILL (or by the OOM killer) cannot remove its
// OUT.tmp-PID; the next run of the same OUT removes those whose writer is gone.
// A live pid, or one we may not signal (EPERM: another user's), is left alone.
void remove_stale_temporaries(const std::string& final_path) {
  namespace fs = std::filesystem;
  const fs::path out(final_path);
  const fs::path dir = out.parent_path().empty() ? fs::path(".") : out.parent_path();
  const std::string prefix = out.filename().string() + ".tmp-";
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string digits = name.substr(prefix.size());
    if (digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos) continue;
    const pid_t pid = static_cast<pid_t>(std::stol(digits));
    if (pid <= 0 || pid == ::getpid()) continue;
    if (::kill(pid, 0) != 0 && errno == ESRCH) {
      std::error_code rm;
      fs::remove(it->path(), rm);
    }
  }
}
}  // namespace

RunWriter::RunWriter(const std::string& final_path, const MillModel& m)
    : final_(final_path), tmp_(final_path + ".tmp-" + std::to_string(::getpid())) {
  remove_stale_temporaries(final_path);
  try {
    impl_ = std::make_unique<Impl>(tmp_, m);
  } catch (...) {
    // The destructor does not run for a constructor that throws, and the file may already exist.
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);
    throw;
  }
}

RunWriter::~RunWriter() {
  if (!done_) abandon();
}

void RunWriter::on_output(const MillModel& m, const MillState& s, const IntervalMeans& means) {
  Impl& f = *impl_;
  put(f.time, s.time);
  put(f.mill_angle, s.mill_angle);
  put(f.mill_omega, s.mill_omega);
  put(f.mill_torque, means.torque);
  for (std::size_t p = 0; p < f.part_torque.size(); ++p) {
    put(f.part_torque[p], means.part_torque[p]);
    f.part_force[p]->append(means.part_force[p].data());
  }
  put(f.mill_torque_now, s.mill_torque);
  put(f.contacts, static_cast<double>(s.contacts.size()));
  const double kt = kinetic_translational(m, s), kr = kinetic_rotational(m, s);
  put(f.ek, kt + kr);
  put(f.ekt, kt);
  put(f.ekr, kr);
  put(f.ep, potential(m, s));
  put(f.eel, s.energy.elastic());
  put(f.win, s.energy.work_in);
  put(f.dis, s.energy.dissipated());
  put(f.dis_n, s.energy.diss_n);
  put(f.dis_t, s.energy.diss_t);
  put(f.dis_r, s.energy.diss_r);
  put(f.dis_torque, s.energy.diss_torque);
  put(f.integrator, s.energy.integrator());
  const bool charge_sample = f.charge_stride > 0 && f.outputs % f.charge_stride == 0;
  ++f.outputs;
  if (!charge_sample) return;
  put(f.charge_time, s.time);
  auto& row = f.row;
  auto vecs = [&](Series* ser, const std::vector<Vec3>& v) {
    row.resize(3 * f.n);
    for (std::size_t i = 0; i < f.n; ++i)
      for (int k = 0; k < 3; ++k) row[3 * i + k] = v[i][k];
    ser->append(row.data());
  };
  vecs(f.pos, s.x);
  vecs(f.vel, s.v);
  vecs(f.omega, s.w);
  row.resize(4 * f.n);
  for (std::size_t i = 0; i < f.n; ++i) {
    const Quat q = body_orientation(m.bodies[i], s.q[i]);
    row[4 * i] = q.w();
    row[4 * i + 1] = q.x();
    row[4 * i + 2] = q.y();
    row[4 * i + 3] = q.z();
  }
  f.quat->append(row.data());
}

void RunWriter::on_step(const MillModel& m, const MillState& s, const Workspace& ws, std::int64_t step_index) {
  impl_->bank.step(m, s, ws, step_index, *impl_);
}

void RunWriter::on_instrumented(const MillModel& m, const MillState& s) {
  for (auto& p : impl_->probes) {
    const int i = p.body;
    put(p.time, s.time);
    p.pos->append(s.x[i].data());
    p.vel->append(s.v[i].data());
    p.omega->append(s.w[i].data());
    const Quat q = body_orientation(m.bodies[i], s.q[i]);
    const double wxyz[4] = {q.w(), q.x(), q.y(), q.z()};
    p.quat->append(wxyz);
    const Vec3 wb = q.conjugate() * s.w[i];  // what a body-fixed gyro measures
    p.omega_body->append(wb.data());
  }
}

void RunWriter::finish(const MillModel& m, const MillState& s, const RunResult& r) {
  impl_->file.set_attr("/", "steps", static_cast<std::int64_t>(s.step));
  impl_->file.set_attr("/energy", "balance_error", balance_error(m, s));
  // What the health watch saw (docs/reliability.md): a complete file had neither past its limits.
  impl_->file.set_attr("/", "max_escaped", static_cast<std::int64_t>(r.max_escaped));
  impl_->file.set_attr("/", "max_overlap_over_radius", r.max_overlap);
  impl_->file.set_attr("/", "complete", std::int64_t{1});
  impl_->file.close();
  std::filesystem::rename(tmp_, final_);
  done_ = true;
}

void RunWriter::abandon() {
  try {
    impl_->file.close();
  } catch (...) {
  }
  std::error_code ec;
  std::filesystem::remove(tmp_, ec);
  done_ = true;
}

}  // namespace millsim::io
