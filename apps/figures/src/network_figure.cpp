// The paper's Fig. 1: a force network drawn over its particles.
#include <algorithm>
#include <cmath>

#include "forcenet/error.hpp"
#include "forcenet/figures/figures.hpp"
#include "forcenet/io/contact_file.hpp"
#include "gnuplot.hpp"
#include "script.hpp"

namespace forcenet::figures {
namespace fs = std::filesystem;
using namespace detail;

std::vector<fs::path> render_network(const fs::path& contacts, const fs::path& positions, const fs::path& out_stem,
                                     const std::string& title) {
  const topology::ContactNetwork net = io::read_contact_file(contacts, positions);
  (void)find_gnuplot();  // before anything is written
  if (!net.has_geometry()) throw InputError(contacts.string() + ": the network has no particle positions");
  if (net.contact_count() == 0) throw InputError(contacts.string() + ": no particle-particle contact to draw");
  const bool three_d = net.dim() == 3;

  double sum = 0;
  for (std::size_t c = 0; c < net.contact_count(); ++c) sum += net.force(c);
  const double mean = sum / static_cast<double>(net.contact_count());
  if (!(mean > 0)) throw InputError(contacts.string() + ": every contact force is 0; nothing to colour by");

  // Line width by force class: the paper's picture makes strong chains thick.
  const std::vector<double> edges = {0.5, 1.0, 1.5, 2.0, 3.0};
  const std::vector<double> widths = {0.6, 1.2, 2.0, 2.8, 3.8, 5.0};
  const double n = static_cast<double>(net.particle_count());
  const double scale = std::clamp(std::sqrt(500.0 / n), 0.35, 1.5);
  std::vector<std::string> classes(widths.size());
  double f_max = 0;
  // Draw weak contacts first so strong ones lie on top: sort contacts by force.
  std::vector<std::size_t> order(net.contact_count());
  for (std::size_t c = 0; c < order.size(); ++c) order[c] = c;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return net.force(a) < net.force(b); });
  for (std::size_t c : order) {
    const double f = net.force(c) / mean;
    f_max = std::max(f_max, f);
    const auto& a = net.position(net.contact_i(c));
    const auto& b = net.position(net.contact_j(c));
    std::size_t k = static_cast<std::size_t>(std::upper_bound(edges.begin(), edges.end(), f) - edges.begin());
    std::string& block = classes[k];
    block += num(a[0]) + " " + num(a[1]) + " ";
    if (three_d) block += num(a[2]) + " ";
    block += num(b[0] - a[0]) + " " + num(b[1] - a[1]) + " ";
    if (three_d) block += num(b[2] - a[2]) + " ";
    block += num(f) + "\n";
  }
  std::string particles;
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (std::size_t p = 0; p < net.particle_count(); ++p) {
    const auto& x = net.position(static_cast<ParticleIndex>(p));
    const double r = net.radius(static_cast<ParticleIndex>(p));
    for (int d = 0; d < (three_d ? 3 : 2); ++d) {
      lo[d] = std::min(lo[d], x[static_cast<std::size_t>(d)] - r);
      hi[d] = std::max(hi[d], x[static_cast<std::size_t>(d)] + r);
    }
    particles += num(x[0]) + " " + num(x[1]) + " ";
    if (three_d) particles += num(x[2]) + " ";
    particles += num(r) + "\n";
  }

  const std::string name = out_stem.filename().string();
  Script s(name, "a force network: particles, contacts coloured and sized by F/<F> (" +
                     contacts.filename().string() + ", " + positions.filename().string() + ")",
           three_d ? 1200 : 1100, three_d ? 1000 : 1000);
  s.datablock("particles", particles);
  std::vector<std::string> elements;
  if (three_d) {
    elements.push_back("$particles using 1:2:3:($4*" + num(2.2 * scale) +
                       ") with points pt 7 ps variable lc rgb '#d9d9d9' notitle");
  } else {
    elements.push_back("$particles using 1:2:3 with circles fillstyle solid 1.0 border lc rgb '#9a9a9a' "
                       "lw 0.6 fillcolor rgb '#eeeeee' notitle");
  }
  for (std::size_t k = 0; k < classes.size(); ++k) {
    if (classes[k].empty()) continue;
    const std::string block = "contacts" + std::to_string(k);
    s.datablock(block, classes[k]);
    elements.push_back("$" + block + (three_d ? " using 1:2:3:4:5:6:7" : " using 1:2:3:4:5") +
                       " with vectors nohead lw " + num(widths[k] * scale) + " lc palette notitle");
  }
  const double cb_hi = std::max(1.0, std::min(4.0, std::ceil(f_max * 2) / 2));
  s.setup("set palette defined (0 '#2c3e91', 0.35 '#3a9bd9', 0.6 '#f2c94c', 0.8 '#e8743b', 1 '#b0172a')");
  s.body("set multiplot layout 1,1 title " + quoted(title) + " noenhanced");
  s.body("set cbrange [0:" + num(cb_hi) + "]");
  s.body("set cblabel 'F/⟨F⟩'");
  s.body("set colorbox");
  if (three_d) {
    s.body("set view 68, 28, 1.0");
    s.body("set view equal xyz");
    s.body("set xyplane relative 0");
    s.body("set xrange [" + num(lo[0]) + ":" + num(hi[0]) + "]");
    s.body("set yrange [" + num(lo[1]) + ":" + num(hi[1]) + "]");
    s.body("set zrange [" + num(lo[2]) + ":" + num(hi[2]) + "]");
    s.body("set xlabel 'x'; set ylabel 'y'; set zlabel 'z'");
    s.body("set border 4095 lw 0.8 lc rgb '#888888'");
    s.body("set tics textcolor rgb '#666666'");
    s.body(plot_command(elements, "splot"));
  } else {
    s.body("set size ratio -1");
    s.body("set xrange [" + num(lo[0]) + ":" + num(hi[0]) + "]");
    s.body("set yrange [" + num(lo[1]) + ":" + num(hi[1]) + "]");
    s.body("unset xtics; unset ytics");
    s.body("set border lw 1.5");
    s.body(plot_command(elements));
  }
  s.body("unset multiplot");

  fs::path dir = out_stem.parent_path();
  if (dir.empty()) dir = ".";
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw Error("cannot create " + dir.string() + ": " + ec.message());
  return s.render(dir);
}

}  // namespace forcenet::figures
