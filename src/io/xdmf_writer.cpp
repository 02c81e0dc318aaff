#include "io/xdmf_writer.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "core/error.hpp"
#include "io/h5file.hpp"

namespace millsim::io {
namespace {

namespace fs = std::filesystem;

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string dims_text(const std::vector<std::size_t>& d) {
  std::string s;
  for (const std::size_t x : d) s += (s.empty() ? "" : " ") + std::to_string(x);
  return s;
}

std::string escape(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// One dataset of the run, declared once at Domain level; `ref` points to it.
struct Heavy {
  std::string ref;
  std::vector<std::size_t> dims;
};

// The frames repeat the same datasets thousands of times, so each is declared
// once and referenced (XDMF 2 Reference): the .xmf stays a few kB per frame.
class Doc {
 public:
  Doc(const H5Reader& f, std::string h5_ref) : f_(f), h5_(std::move(h5_ref)) {}

  Heavy heavy(const std::string& path) {
    const H5Reader::NumberType t = f_.number_type(path);
    const std::vector<std::size_t> dims = f_.dims(path);
    const std::string attrs = std::string("NumberType=\"") + (t.is_float ? "Float" : "Int") + "\" Precision=\"" +
                              std::to_string(t.bytes) + "\" Format=\"HDF\"";
    return Heavy{define(attrs, dims, escape(h5_ + ":" + path)), dims};
  }

  // start, stride 1 and count per dimension; `shape` is the selection's own shape.
  static std::string slab(const Heavy& h, const std::vector<std::size_t>& start, const std::vector<std::size_t>& count,
                          const std::vector<std::size_t>& shape) {
    return "<DataItem ItemType=\"HyperSlab\" Dimensions=\"" + dims_text(shape) + "\">" + table(start, count) + h.ref +
           "</DataItem>";
  }

  // Row k of a [T, ...] series, shaped as the row.
  static std::string row(const Heavy& h, std::size_t k) {
    std::vector<std::size_t> start(h.dims.size(), 0), count = h.dims;
    start[0] = k;
    count[0] = 1;
    return slab(h, start, count, {h.dims.begin() + 1, h.dims.end()});
  }

  // Column c of a [V, 3] dataset, declared once.
  std::string column(const Heavy& h, std::size_t c) {
    return define("ItemType=\"HyperSlab\"", {h.dims[0]}, table({0, c}, {h.dims[0], 1}) + h.ref);
  }

  // Entry i of a 1-D dataset, declared once.
  std::string entry(const Heavy& h, std::size_t i) { return define("ItemType=\"HyperSlab\"", {1}, table({i}, {1}) + h.ref); }

  const std::string& declarations() const { return prelude_; }

 private:
  static std::string table(const std::vector<std::size_t>& start, const std::vector<std::size_t>& count) {
    std::vector<std::size_t> t = start;
    t.insert(t.end(), start.size(), 1);
    t.insert(t.end(), count.begin(), count.end());
    return "<DataItem Dimensions=\"3 " + std::to_string(start.size()) + "\">" + dims_text(t) + "</DataItem>";
  }

  std::string define(const std::string& attrs, const std::vector<std::size_t>& dims, const std::string& content) {
    const std::string name = "d" + std::to_string(count_++);
    prelude_ += "<DataItem Name=\"" + name + "\" Dimensions=\"" + dims_text(dims) + "\" " + attrs + ">" + content +
                "</DataItem>\n";
    return "<DataItem Reference=\"XML\" Dimensions=\"" + dims_text(dims) + "\">/Xdmf/Domain/DataItem[@Name=\"" + name +
           "\"]</DataItem>";
  }

  const H5Reader& f_;
  std::string h5_;
  std::string prelude_;
  int count_ = 0;
};

std::string attribute(const std::string& name, const std::string& type, const std::string& data) {
  return "<Attribute Name=\"" + name + "\" AttributeType=\"" + type + "\" Center=\"Node\">" + data + "</Attribute>";
}

std::string time_tag(double t) { return "<Time Value=\"" + num(t) + "\"/>"; }

std::string open_temporal(const std::string& name) {
  return "<Grid Name=\"" + escape(name) + "\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
}

std::string open_uniform(const std::string& name) { return "<Grid Name=\"" + escape(name) + "\">"; }

// One frame of the .xmf: a charge sample (or an output sample without the charge).
struct Frame {
  std::size_t sample;  // row in the per-body series (or in /time)
  double time, mill_angle;
};

// The whole charge and the instrumented bodies, one Polyvertex grid per frame.
std::string all_bodies(const H5Reader& f, Doc& d, const std::vector<Frame>& frames) {
  const Heavy pos = d.heavy("/bodies/position"), vel = d.heavy("/bodies/velocity"),
              spin = d.heavy("/bodies/angular_velocity"), quat = d.heavy("/bodies/orientation");
  const std::string constants = attribute("radius", "Scalar", d.heavy("/bodies/radius").ref) +
                                attribute("mass", "Scalar", d.heavy("/bodies/mass").ref) +
                                (f.has("/bodies/instrumented")
                                     ? attribute("instrumented", "Scalar", d.heavy("/bodies/instrumented").ref)
                                     : std::string());
  const std::string topology =
      "<Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" + std::to_string(pos.dims.at(1)) + "\"/>";
  std::string x = open_temporal("bodies");
  for (const Frame& fr : frames) {
    x += open_uniform("bodies") + time_tag(fr.time) + topology;
    x += "<Geometry GeometryType=\"XYZ\">" + Doc::row(pos, fr.sample) + "</Geometry>";
    x += attribute("velocity", "Vector", Doc::row(vel, fr.sample));
    x += attribute("angular_velocity", "Vector", Doc::row(spin, fr.sample));
    x += attribute("orientation", "Matrix", Doc::row(quat, fr.sample));
    x += constants + "</Grid>\n";
  }
  return x + "</Grid>\n";
}

std::size_t nearest(const std::vector<double>& sorted, double t) {
  auto it = std::lower_bound(sorted.begin(), sorted.end(), t);
  if (it == sorted.end()) return sorted.size() - 1;
  if (it != sorted.begin() && t - *(it - 1) < *it - t) --it;
  return static_cast<std::size_t>(it - sorted.begin());
}

// A run without the charge series: each instrumented body from its own
// series, at its sample nearest each frame's time.
std::string instrumented_body(const H5Reader& f, Doc& d, const std::string& name, std::size_t index,
                              const std::vector<Frame>& frames) {
  const std::string g = "/instrumented/" + name;
  const std::vector<double> own = f.read(g + "/time");
  if (own.empty()) return "";
  const Heavy pos = d.heavy(g + "/position"), vel = d.heavy(g + "/velocity"),
              spin = d.heavy(g + "/angular_velocity"), quat = d.heavy(g + "/orientation");
  const std::string constants = attribute("radius", "Scalar", d.entry(d.heavy("/bodies/radius"), index)) +
                                attribute("mass", "Scalar", d.entry(d.heavy("/bodies/mass"), index));
  std::string x = open_temporal(name);
  for (const Frame& fr : frames) {
    const std::size_t j = nearest(own, fr.time);
    x += open_uniform(name) + time_tag(fr.time) + "<Topology TopologyType=\"Polyvertex\" NumberOfElements=\"1\"/>";
    x += "<Geometry GeometryType=\"XYZ\">" + Doc::slab(pos, {j, 0}, {1, 3}, {1, 3}) + "</Geometry>";
    x += attribute("velocity", "Vector", Doc::slab(vel, {j, 0}, {1, 3}, {1, 3}));
    x += attribute("angular_velocity", "Vector", Doc::slab(spin, {j, 0}, {1, 3}, {1, 3}));
    x += attribute("orientation", "Matrix", Doc::slab(quat, {j, 0}, {1, 4}, {1, 4}));
    x += constants + "</Grid>\n";
  }
  return x + "</Grid>\n";
}

// XDMF has no transform element, so the rotation by the mill angle is an XDMF
// Function of the stored mill-frame vertices with cos and sin as constants.
std::string mill_part(Doc& d, const std::string& name, const std::vector<Frame>& frames) {
  const std::string g = "/mill/parts_mesh/" + name;
  const Heavy v = d.heavy(g + "/vertices"), tri = d.heavy(g + "/triangles");
  const std::string nv = std::to_string(v.dims.at(0));
  const std::string cx = d.column(v, 0), cy = d.column(v, 1), cz = d.column(v, 2);
  // Inline, so the topology's first DataItem has no text: vtkXdmfReader then
  // keeps its geometry cache off, which (keyed on that text) would show every
  // frame with the first frame's rotation.
  const std::string topology = "<Topology TopologyType=\"Triangle\" NumberOfElements=\"" +
                               std::to_string(tri.dims.at(0)) + "\">" + Doc::slab(tri, {0, 0}, tri.dims, tri.dims) +
                               "</Topology>";
  auto function = [&](const std::string& expr) {
    return "<DataItem ItemType=\"Function\" Function=\"" + expr + "\" Dimensions=\"" + nv + "\">" + cx + cy +
           "</DataItem>";
  };
  std::string x = open_temporal(name);
  for (const Frame& fr : frames) {
    const std::string c = num(std::cos(fr.mill_angle)), s = num(std::sin(fr.mill_angle));
    x += open_uniform(name) + time_tag(fr.time) + topology;
    x += "<Geometry GeometryType=\"X_Y_Z\">" + function("$0*" + c + "-$1*" + s) + function("$0*" + s + "+$1*" + c) +
         cz + "</Geometry></Grid>\n";
  }
  return x + "</Grid>\n";
}

std::string document(const std::string& run_path, const std::string& xmf_path, std::size_t every) {
  if (!fs::exists(run_path)) throw InputError(run_path + ": no such run file");
  const H5Reader f(run_path);
  for (const char* p : {"/time", "/mill/angle", "/bodies/name", "/bodies/radius", "/bodies/mass"})
    if (!f.has(p)) throw InputError(run_path + ": not a millsim run file (no " + std::string(p) + ")");
  require_complete_run(f, run_path);
  const fs::path dir = fs::absolute(xmf_path).parent_path();
  const std::string ref = fs::absolute(run_path).lexically_normal().lexically_relative(dir.lexically_normal()).string();
  Doc d(f, ref);

  const std::vector<double> angle = f.read("/mill/angle");
  const bool full = f.has("/bodies/position");
  std::vector<double> times = f.read("/time");
  std::size_t stride = 1;  // output samples per frame sample
  if (full && f.has("/bodies/time")) {
    times = f.read("/bodies/time");
    stride = static_cast<std::size_t>(std::max<std::int64_t>(1, f.attr_int("/", "charge_stride")));
  }
  std::vector<Frame> frames;
  for (std::size_t k = 0; k < times.size(); k += every)
    frames.push_back(Frame{k, times[k], angle.at(std::min(k * stride, angle.size() - 1))});

  std::string grids;
  if (full) {
    grids += all_bodies(f, d, frames);
  } else {
    const std::vector<std::string> names = f.read_strings("/bodies/name");
    for (std::size_t i = 0; i < names.size(); ++i)
      if (f.has("/instrumented/" + names[i] + "/position")) grids += instrumented_body(f, d, names[i], i, frames);
  }
  if (f.has("/mill/parts"))
    for (const std::string& part : f.read_strings("/mill/parts"))
      if (f.has("/mill/parts_mesh/" + part + "/vertices")) grids += mill_part(d, part, frames);
  return "<?xml version=\"1.0\" ?>\n<!-- millsim run " + escape(ref) +
         ": every number is in the HDF5 file (docs/output-format.md, Opening a run in ParaView) -->\n"
         "<Xdmf Version=\"2.0\">\n<Domain>\n" +
         d.declarations() + grids + "</Domain>\n</Xdmf>\n";
}

}  // namespace

std::size_t xdmf_every_for(const std::string& run_path, std::size_t max_frames) {
  const H5Reader f(run_path);
  const std::string clock = f.has("/bodies/time") ? "/bodies/time" : "/time";
  const std::size_t n = f.has(clock) ? f.dims(clock).at(0) : 0;
  return std::max<std::size_t>(1, (n + max_frames - 1) / std::max<std::size_t>(1, max_frames));
}

std::string default_xdmf_path(const std::string& run_path) {
  const fs::path p(run_path);
  if (p.extension() == ".h5") return fs::path(p).replace_extension(".xmf").string();
  return run_path + ".xmf";
}

void write_xdmf(const std::string& run_path, const std::string& xmf_path, std::size_t every) {
  if (every == 0) throw InputError(xmf_path + ": --every must be at least 1");
  const std::string text = document(run_path, xmf_path, every);
  const std::string tmp = xmf_path + ".tmp-" + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary);
    if (out) out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.close();
    if (!out) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw InputError(xmf_path + ": cannot write");
    }
  }
  fs::rename(tmp, xmf_path);
}

}  // namespace millsim::io
