#include "experiments/scene/timeseries_writer.h"

#include <charconv>
#include <sstream>
#include <stdexcept>

#include "experiments/scene/output_files.h"

namespace demcal::scene {

TimeSeriesWriter::TimeSeriesWriter(std::filesystem::path file, const World& world)
    : file_(std::move(file)) {
  columns_ = {"step",         "time[s]",        "kinetic_energy[J]",    "contacts",
              "wall_contacts", "max_overlap[m]", "bonds_intact",         "bonds_broken",
              "bonds_broken_tension", "bonds_broken_shear", "active_particles"};
  for (const LineWall& w : world.walls()) {
    columns_.push_back(w.name + "_fx[N]");
    columns_.push_back(w.name + "_fy[N]");
  }
  for (std::size_t g = 0; g < world.groups().size(); ++g) {
    if (!world.groups()[g].fix) continue;
    fixed_groups_.push_back(static_cast<int>(g));
    columns_.push_back(world.groups()[g].name + "_fx[N]");
    columns_.push_back(world.groups()[g].name + "_fy[N]");
  }
}

std::string TimeSeriesWriter::header() const {
  std::string h;
  for (std::size_t k = 0; k < columns_.size(); ++k) h += (k ? "," : "") + columns_[k];
  return h;
}

void TimeSeriesWriter::start() {
  out_.close();
  write_file_atomically(file_, header() + "\n");
  out_.open(file_, std::ios::binary | std::ios::app);
  if (!out_) throw std::runtime_error("cannot append to " + file_.string());
}

void TimeSeriesWriter::resume(int64_t step) {
  out_.close();
  std::ifstream in(file_, std::ios::binary);
  if (!in) throw std::runtime_error("cannot resume: " + file_.string() + " is missing");
  std::string line, kept;
  if (!std::getline(in, line) || line != header())
    throw std::runtime_error("cannot resume: the header of " + file_.string() +
                             " does not match this scene");
  kept = line + "\n";
  while (std::getline(in, line)) {
    int64_t row_step = -1;
    const auto r = std::from_chars(line.data(), line.data() + line.size(), row_step);
    if (r.ec != std::errc() || row_step > step) break;
    kept += line + "\n";
  }
  in.close();
  write_file_atomically(file_, kept);
  out_.open(file_, std::ios::binary | std::ios::app);
  if (!out_) throw std::runtime_error("cannot append to " + file_.string());
}

void TimeSeriesWriter::write_row(const World& world, int64_t broken_tension,
                                 int64_t broken_shear) {
  const ContactStats stats = world.contact_stats();
  std::string row;
  append_number(row, world.step_count());
  auto add = [&](auto v) {
    row += ',';
    append_number(row, v);
  };
  add(world.time());
  add(world.kinetic_energy());
  add(stats.contacts);
  add(stats.wall_contacts);
  add(stats.max_overlap);
  add(world.bonds_intact());
  add(broken_tension + broken_shear);
  add(broken_tension);
  add(broken_shear);
  add(world.num_active());
  for (const LineWall& w : world.walls()) {
    add(w.force.x);
    add(w.force.y);
  }
  for (int g : fixed_groups_) {
    const Vec2 f = world.group_contact_force(g);
    add(f.x);
    add(f.y);
  }
  row += '\n';
  out_ << row;
  out_.flush();
  if (!out_) throw std::runtime_error("could not write " + file_.string());
}

}  // namespace demcal::scene
