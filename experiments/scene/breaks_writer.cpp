#include "experiments/scene/breaks_writer.h"

#include <stdexcept>

#include "experiments/scene/output_files.h"

namespace demcal::scene {

std::string BreaksWriter::rows(const World& world, std::size_t from) {
  std::string out;
  const auto& breaks = world.bond_breaks();
  for (std::size_t k = from; k < breaks.size(); ++k) {
    const BondBreak& b = breaks[k];
    const int64_t step = b.step + 1;
    append_number(out, step);
    out += ',';
    append_number(out, static_cast<double>(step) * world.time_step());
    for (int64_t v : {int64_t{b.bond}, int64_t{b.i}, int64_t{b.j}}) {
      out += ',';
      append_number(out, v);
    }
    out += ',';
    append_number(out, b.position.x);
    out += ',';
    append_number(out, b.position.y);
    out += ',';
    out += to_string(b.mode);
    out += '\n';
    (b.mode == BreakMode::kTension ? tension_ : b.mode == BreakMode::kShear ? shear_ : compression_) += 1;
  }
  return out;
}

void BreaksWriter::start(const World& world) {
  out_.close();
  tension_ = shear_ = compression_ = 0;
  write_file_atomically(file_, "step,time[s],bond,i,j,x[m],y[m],mode\n" + rows(world, 0));
  written_ = world.bond_breaks().size();
  out_.open(file_, std::ios::binary | std::ios::app);
  if (!out_) throw std::runtime_error("cannot append to " + file_.string());
}

void BreaksWriter::append_new(const World& world) {
  if (world.bond_breaks().size() == written_) return;
  out_ << rows(world, written_);
  out_.flush();
  written_ = world.bond_breaks().size();
  if (!out_) throw std::runtime_error("could not write " + file_.string());
}

}  // namespace demcal::scene
