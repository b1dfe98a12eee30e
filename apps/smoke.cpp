#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include "solver/world.h"
using namespace demcal;
int main(int argc, char** argv) {
  std::string file = argc > 1 ? argv[1] : "/work/shared/bench/lammps/dense.txt";
  int steps = argc > 2 ? std::stoi(argv[2]) : 2000;
  bool lid = file.find("dense") != std::string::npos;
  WorldSetup s;
  Material m; m.name = "g"; m.shear_modulus = 1e7 / 2.6; m.poisson_ratio = 0.3; m.density = 2500; m.friction = 0.3; m.restitution = 0.8;
  s.materials = {m};
  s.groups = {Group{"all"}};
  s.options.gravity = {0, -9.81};
  if (argc > 3) s.options.skin = std::stod(argv[3]);
  std::ifstream in(file); std::string line;
  while (std::getline(in, line)) { if (line.empty() || line[0]=='#') continue; std::istringstream ls(line); int id, t; ParticleInit p; ls >> id >> t >> p.radius >> p.position.x >> p.position.y >> p.velocity.x >> p.velocity.y; s.particles.push_back(p);}
  s.walls.push_back(LineWall{"left", {0, -1}, {0, 1}}); s.walls.push_back(LineWall{"right", {0.2, 1}, {0.2, -1}}); s.walls.push_back(LineWall{"floor", {-1, 0}, {1.2, 0}});
  if (lid) { LineWall w{"lid", {-1, 0.191331236}, {1.2, 0.191331236}}; w.velocity = {0, -0.02}; s.walls.push_back(w);} 
  World w(std::move(s));
  std::printf("dt_crit %g\n", w.critical_time_step());
  w.set_time_step(1e-5);
  for (int k = 0; k < 200; ++k) w.step();
  auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < steps && w.step(); ++k) {}
  double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  auto cs = w.contact_stats();
  std::printf("%s threads %d steps %d  %.3f s  psps %.3g  contacts/particle %.2f rebuilds %ld ke %g status %s %s\n", file.c_str(), w.threads(), steps, sec, w.num_particles()*double(steps)/sec, 2.0*cs.contacts/w.num_particles(), (long)w.rebuild_count(), w.kinetic_energy(), to_string(w.status().state), w.status().message.c_str());
}
