// `granmix export`: a run's particle snapshots for ParaView (VTK XML
// PolyData, one .vtp per snapshot, and a .pvd time series) or for OVITO
// (extended XYZ, every frame in one .xyz file), or as a LAMMPS dump (every
// frame in one .lammpstrj file).
#include <CLI/CLI.hpp>

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIdTypeArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkUnsignedCharArray.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkTypeInt64Array.h>
#include <vtkErrorCode.h>
#include <vtkXMLPolyDataWriter.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <vector>

#include "cli_checks.hpp"
#include "commands.hpp"
#include "io/atomic_file.hpp"
#include "render_common.hpp"
#include "snapshot_file.hpp"

namespace granmix::cli {
namespace fs = std::filesystem;

namespace {

vtkSmartPointer<vtkDoubleArray> scalar_field(const char* name, double value) {
  auto a = vtkSmartPointer<vtkDoubleArray>::New();
  a->SetName(name);
  a->SetNumberOfValues(1);
  a->SetValue(0, value);
  return a;
}

// Writes `pd` to `file`'s temporary path (VTK XML, zlib-compressed raw
// binary). Throws io::OutputError naming the file.
void write_polydata(vtkPolyData* pd, const io::AtomicFile& file);

// A point array of N 3-vectors stored [i * 3 + d].
vtkSmartPointer<vtkDoubleArray> vector_array(const char* name, const std::vector<double>& values) {
  auto a = vtkSmartPointer<vtkDoubleArray>::New();
  a->SetName(name);
  a->SetNumberOfComponents(3);
  const auto n = static_cast<vtkIdType>(values.size() / 3);
  a->SetNumberOfTuples(n);
  for (vtkIdType i = 0; i < n; ++i) {
    const std::size_t k = 3 * static_cast<std::size_t>(i);
    a->SetTuple3(i, values[k], values[k + 1], values[k + 2]);
  }
  return a;
}

// One snapshot as PolyData: points with a vertex each (so that ParaView's
// Surface and Points representations show them; Point Gaussian with the
// `radius` array draws them as spheres). Written to the file's temporary
// path: the caller commits it.
void write_vtp(const Snapshot& s, const Spec& spec, const io::AtomicFile& file) {
  const std::size_t n = s.species.size();
  const auto N = static_cast<vtkIdType>(n);
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(N);
  vtkNew<vtkUnsignedCharArray> species;
  species->SetName("species");
  species->SetNumberOfValues(N);
  vtkNew<vtkTypeInt64Array> id;  // /particles/all/id: the particle's index, the same in every frame
  id->SetName("id");
  id->SetNumberOfValues(N);
  vtkNew<vtkDoubleArray> mass, diameter, radius, velocity;
  mass->SetName("mass");
  diameter->SetName("diameter");
  radius->SetName("radius");
  velocity->SetName("velocity");
  velocity->SetNumberOfComponents(3);
  mass->SetNumberOfValues(N);
  diameter->SetNumberOfValues(N);
  radius->SetNumberOfValues(N);
  velocity->SetNumberOfTuples(N);
  const auto& sp = spec.system.species;
  for (vtkIdType i = 0; i < N; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    points->SetPoint(i, s.position[3 * k], s.position[3 * k + 1], s.position[3 * k + 2]);
    velocity->SetTuple3(i, s.velocity[3 * k], s.velocity[3 * k + 1], s.velocity[3 * k + 2]);
    species->SetValue(i, s.species[k]);
    id->SetValue(i, i);
    const SpeciesSpec& a = sp[s.species[k]];  // SnapshotFile::read checked the index
    mass->SetValue(i, a.mass);
    diameter->SetValue(i, a.diameter);
    radius->SetValue(i, 0.5 * a.diameter);
  }
  vtkNew<vtkIdTypeArray> offsets, connectivity;
  offsets->SetNumberOfValues(N + 1);
  connectivity->SetNumberOfValues(N);
  for (vtkIdType i = 0; i <= N; ++i) offsets->SetValue(i, i);
  for (vtkIdType i = 0; i < N; ++i) connectivity->SetValue(i, i);
  vtkNew<vtkCellArray> verts;
  verts->SetData(offsets, connectivity);

  vtkNew<vtkPolyData> pd;
  pd->SetPoints(points);
  pd->SetVerts(verts);
  pd->GetPointData()->AddArray(id);
  pd->GetPointData()->AddArray(species);
  pd->GetPointData()->AddArray(mass);
  pd->GetPointData()->AddArray(diameter);
  pd->GetPointData()->AddArray(radius);
  pd->GetPointData()->AddArray(velocity);
  if (!s.angular_velocity.empty()) pd->GetPointData()->AddArray(vector_array("angular_velocity", s.angular_velocity));
  pd->GetPointData()->SetActiveScalars("species");
  pd->GetPointData()->SetActiveVectors("velocity");
  // ParaView reads TimeValue as the time of the data set.
  pd->GetFieldData()->AddArray(scalar_field("TimeValue", s.tau));
  if (spec.system.boundary == Boundary::vibrated) {  // a periodic box has no plate
    pd->GetFieldData()->AddArray(scalar_field("plate_height", s.plate_height));
    pd->GetFieldData()->AddArray(scalar_field("plate_velocity", s.plate_velocity));
  }
  // The names of the species indices, for a legend (ParaView shows the
  // index as a number).
  vtkNew<vtkStringArray> names;
  names->SetName("species_names");
  for (const SpeciesSpec& a : sp) names->InsertNextValue(a.name);
  pd->GetFieldData()->AddArray(names);
  vtkNew<vtkDoubleArray> box;
  box->SetName("box");
  box->SetNumberOfValues(3);
  for (int d = 0; d < 3; ++d) box->SetValue(d, s.box[static_cast<std::size_t>(d)]);
  pd->GetFieldData()->AddArray(box);
  write_polydata(pd, file);
}

// The box's twelve edges and, in a vibrated box, the plate at this frame's
// height, as lines and a quad (cell data `part`: 0 box, 1 plate): what
// ParaView's Outline of the particles cannot show (it outlines the particles).
void write_walls_vtp(const Snapshot& s, bool vibrated, const io::AtomicFile& file) {
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  for (int k = 0; k < 8; ++k)
    points->InsertNextPoint((k & 1) ? s.box[0] : 0.0, (k & 2) ? s.box[1] : 0.0, (k & 4) ? s.box[2] : 0.0);
  vtkNew<vtkCellArray> lines;
  vtkNew<vtkUnsignedCharArray> part;
  part->SetName("part");
  for (int a = 0; a < 8; ++a)
    for (int bit : {1, 2, 4})
      if (!(a & bit)) {  // the edge from corner a along the axis of `bit`
        const vtkIdType edge[2] = {a, a | bit};
        lines->InsertNextCell(2, edge);
        part->InsertNextValue(0);
      }
  vtkNew<vtkPolyData> pd;
  pd->SetPoints(points);
  pd->SetLines(lines);
  if (vibrated) {
    vtkNew<vtkCellArray> quad;
    vtkIdType corners[4];
    for (int k = 0; k < 4; ++k) {
      const double x = (k == 1 || k == 2) ? s.box[0] : 0.0, y = k >= 2 ? s.box[1] : 0.0;
      corners[k] = points->InsertNextPoint(x, y, s.plate_height);
    }
    quad->InsertNextCell(4, corners);
    pd->SetPolys(quad);
    part->InsertNextValue(1);  // cell data run over the lines, then the polygons
  }
  pd->GetCellData()->AddArray(part);
  pd->GetFieldData()->AddArray(scalar_field("TimeValue", s.tau));
  write_polydata(pd, file);
}

void write_polydata(vtkPolyData* pd, const io::AtomicFile& file) {
  const fs::path& out = file.final_path();
  vtkNew<vtkXMLPolyDataWriter> writer;
  writer->SetInputData(pd);
  writer->SetFileName(file.temp_path().string().c_str());
  writer->SetDataModeToAppended();
  writer->EncodeAppendedDataOff();  // raw binary
  writer->SetCompressorTypeToZLib();
  // VTK's own report of a failed write is a page of pipeline internals: keep
  // it off the terminal and name the error instead.
  const bool warnings = vtkObject::GetGlobalWarningDisplay() != 0;
  vtkObject::GlobalWarningDisplayOff();
  const int wrote = writer->Write();
  vtkObject::SetGlobalWarningDisplay(warnings);
  if (wrote != 1 || writer->GetErrorCode() != 0) {
    const unsigned long code = writer->GetErrorCode();
    const char* why = code ? vtkErrorCode::GetStringFromErrorCode(code) : nullptr;
    throw io::OutputError("cannot write '" + out.string() + "'" +
                          (code == vtkErrorCode::OutOfDiskSpaceError ? std::string(": the disk is full")
                           : why ? ": " + std::string(why)
                                 : std::string()));
  }
}

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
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

// The comment line of an extended-XYZ frame (OVITO, ASE): the cell, its
// periodicity, the columns (with rough spheres' angular velocities, then the
// particle's id, /particles/all/id, last: OVITO reads a column `id` as the
// Particle Identifier), and the frame's time and, in a vibrated box (walled along z), the plate.
std::string xyz_header(const Snapshot& s, const std::array<bool, 3>& periodic) {
  char buf[512];
  int n = std::snprintf(buf, sizeof buf,
                        "Lattice=\"%.17g 0 0 0 %.17g 0 0 0 %.17g\" Origin=\"0 0 0\" "
                        "Properties=species:S:1:pos:R:3:velo:R:3:mass:R:1:radius:R:1%s:id:I:1 Time=%.17g pbc=\"%c %c %c\"",
                        s.box[0], s.box[1], s.box[2], s.angular_velocity.empty() ? "" : ":angular_velocity:R:3", s.tau, periodic[0] ? 'T' : 'F', periodic[1] ? 'T' : 'F',
                        periodic[2] ? 'T' : 'F');
  if (!periodic[2] && n > 0 && static_cast<std::size_t>(n) < sizeof buf)
    std::snprintf(buf + n, sizeof buf - static_cast<std::size_t>(n), " plate_height=%.17g plate_velocity=%.17g",
                  s.plate_height, s.plate_velocity);
  return buf;
}

// The species' names as columns of XYZ lines: white space (a config may
// name a species "big grain") would split a line, so it becomes '_'; a name
// that then equals another's ("big_grain") gets its species index appended.
std::vector<std::string> xyz_tokens(const std::vector<SpeciesSpec>& species) {
  std::vector<std::string> tokens;
  for (const SpeciesSpec& a : species) {
    std::string token = a.name;
    for (char& c : token)
      if (std::isspace(static_cast<unsigned char>(c))) c = '_';
    tokens.push_back(token);
  }
  for (std::size_t a = 0; a < tokens.size(); ++a)
    if (tokens[a] != species[a].name && std::count(tokens.begin(), tokens.end(), tokens[a]) > 1)
      tokens[a] += "_" + std::to_string(a);
  return tokens;
}

// SIGINT or SIGTERM between frames: unwinding removes the temporary files,
// and the command exits with status 130 like every interrupted command.
struct Interrupted : std::runtime_error {
  Interrupted() : std::runtime_error("interrupted: nothing was exported (the earlier files are as they were)") {}
};
void throw_if_interrupted() {
  if (interrupted()) throw Interrupted();
}

// The VTP set: each frame's particles as DIR/RUN_<k>.vtp and its walls as
// DIR/walls/RUN_<k>.vtp, with a .pvd of each. Every file stays under its
// temporary name until all are written, then they are renamed, the walls'
// set first and the particles' .pvd last. A failure while writing (a full
// disk, a damaged frame, an interrupt) leaves the previous sets in place;
// only a failing rename, after everything was written, could leave them
// mixed. The disk must hold both sets meanwhile. The walls go in their own
// folder so that RUN_*.vtp are the particles' frames alone.
void export_vtp(const SnapshotFile& file, const ExportOptions& o, const std::string& stem) {
  const Spec& spec = file.spec();
  const fs::path dir = o.out_dir, walls_dir = dir / "walls";
  const io::OutputDir walls_folder(walls_dir);  // removed again if nothing is written
  const std::string head =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      "  <Collection>\n";
  const std::string tail = "  </Collection>\n</VTKFile>\n";
  std::string pvd = head, walls_pvd = head;
  std::vector<std::unique_ptr<io::AtomicFile>> written, walls;
  const auto dataset = [](double tau, const std::string& leaf) {
    return "    <DataSet timestep=\"" + num(tau, "%.17g") + "\" group=\"\" part=\"0\" file=\"" + xml_escape(leaf) +
           "\"/>\n";
  };
  const bool vibrated = spec.system.boundary == Boundary::vibrated;
  for (std::size_t k = 0; k < file.frames(); k += o.every) {
    throw_if_interrupted();
    const Snapshot s = file.read(k);
    char name[64];
    std::snprintf(name, sizeof name, "_%05zu.vtp", k);
    const std::string leaf = stem + name;
    written.push_back(std::make_unique<io::AtomicFile>(dir / leaf));
    write_vtp(s, spec, *written.back());
    walls.push_back(std::make_unique<io::AtomicFile>(walls_dir / leaf));
    write_walls_vtp(s, vibrated, *walls.back());
    pvd += dataset(s.tau, leaf);
    walls_pvd += dataset(s.tau, leaf);
  }
  io::AtomicFile index(dir / (stem + ".pvd")), walls_index(walls_dir / (stem + ".pvd"));
  io::write_text(index, pvd + tail);
  io::write_text(walls_index, walls_pvd + tail);
  throw_if_interrupted();
  for (const auto& f : walls) f->commit();
  walls_index.commit();
  for (const auto& f : written) f->commit();
  index.commit();
  if (o.quiet) return;
  std::printf("granmix export: %zu snapshots of %s particles to %s (%s_*.vtp); open %s in ParaView, and %s "
              "for the box%s\n",
              written.size(), grouped(file.particles()).c_str(), dir.string().c_str(), stem.c_str(),
              index.final_path().string().c_str(), walls_index.final_path().string().c_str(),
              vibrated ? " and the plate" : "");
  std::vector<std::string> names;
  for (const auto& f : written) names.push_back(f->final_path().filename().string());
  note_leftovers("export", dir, leftover_files(dir, stem + "_", 5, {".vtp"}, names));
  note_leftovers("export", walls_dir, leftover_files(walls_dir, stem + "_", 5, {".vtp"}, names));
}

// One text file of the frames (every o.every-th), written through an
// AtomicFile: `write_frame(f, k, s)` prints frame k. Returns the frames written.
template <class WriteFrame>
std::size_t write_frames_text(const SnapshotFile& file, const ExportOptions& o, const fs::path& out,
                              WriteFrame write_frame) {
  std::size_t frames = 0;
  io::AtomicFile af(out);
  {
    std::FILE* f = std::fopen(af.temp_path().c_str(), "wb");
    if (!f) throw io::OutputError("cannot write '" + out.string() + "'");
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> guard(f, std::fclose);
    std::vector<char> buffer(1 << 20);
    std::setvbuf(f, buffer.data(), _IOFBF, buffer.size());
    for (std::size_t k = 0; k < file.frames(); k += o.every) {
      throw_if_interrupted();
      write_frame(f, k, file.read(k));
      ++frames;
    }
    if (std::fflush(f) != 0 || std::ferror(f)) throw io::OutputError("cannot write '" + out.string() + "'");
  }
  af.commit();
  return frames;
}

// One extended-XYZ file of every frame, DIR/RUN.xyz, for OVITO.
void export_xyz(const SnapshotFile& file, const ExportOptions& o, const std::string& stem) {
  const fs::path out = fs::path(o.out_dir) / (stem + ".xyz");
  const auto& sp = file.spec().system.species;
  const std::vector<std::string> tokens = xyz_tokens(sp);
  const std::size_t frames = write_frames_text(file, o, out, [&](std::FILE* f, std::size_t, const Snapshot& s) {
      std::fprintf(f, "%zu\n%s\n", s.species.size(), xyz_header(s, file.periodic()).c_str());
      for (std::size_t i = 0; i < s.species.size(); ++i) {
        const SpeciesSpec& a = sp[s.species[i]];  // SnapshotFile::read checked the index
        std::fprintf(f, "%s %.10g %.10g %.10g %.10g %.10g %.10g %.10g %.10g", tokens[s.species[i]].c_str(),
                     s.position[3 * i], s.position[3 * i + 1], s.position[3 * i + 2], s.velocity[3 * i],
                     s.velocity[3 * i + 1], s.velocity[3 * i + 2], a.mass, 0.5 * a.diameter);
        if (!s.angular_velocity.empty())
          std::fprintf(f, " %.10g %.10g %.10g", s.angular_velocity[3 * i], s.angular_velocity[3 * i + 1],
                       s.angular_velocity[3 * i + 2]);
        std::fprintf(f, " %zu\n", i);
      }
  });
  if (o.quiet) return;
  std::printf("granmix export: %zu frames of %s particles to %s (extended XYZ, for OVITO)\n", frames,
              grouped(file.particles()).c_str(), out.string().c_str());
  for (std::size_t a = 0; a < sp.size(); ++a)
    if (tokens[a] != sp[a].name)
      std::fprintf(stderr, "granmix export: note: species '%s' is written as %s (a column of an XYZ line "
                   "holds no spaces, and each species needs its own name)\n",
                   sp[a].name.c_str(), tokens[a].c_str());
}

// One LAMMPS text dump of every frame, DIR/RUN.lammpstrj, in the layout of
// LAMMPS's `dump custom` with `dump_modify time yes` (docs.lammps.org/dump.html),
// which OVITO and many scripts read: per frame the lines ITEM: TIME (tau),
// ITEM: TIMESTEP (the file's step: events run so far), ITEM: NUMBER OF
// ATOMS, ITEM: BOX BOUNDS with a two-letter flag per axis (pp periodic, ff
// fixed walls) and its lo and hi, then ITEM: ATOMS naming the columns, one
// line per particle (with omegax omegay omegaz for rough spheres). LAMMPS
// counts ids and types from 1: id = index + 1, type = species + 1.
void export_lammps(const SnapshotFile& file, const ExportOptions& o, const std::string& stem) {
  const fs::path out = fs::path(o.out_dir) / (stem + ".lammpstrj");
  const auto& sp = file.spec().system.species;
  const std::array<bool, 3> periodic = file.periodic();
  const std::size_t frames = write_frames_text(file, o, out, [&](std::FILE* f, std::size_t k, const Snapshot& s) {
      // along a walled z the plate may sit below 0, and the particles on it
      const double zlo = periodic[2] ? 0.0 : std::min(0.0, s.plate_height);
      std::fprintf(f, "ITEM: TIME\n%.17g\nITEM: TIMESTEP\n%lld\nITEM: NUMBER OF ATOMS\n%zu\n", s.tau,
                   static_cast<long long>(file.steps()[k]), s.species.size());
      std::fprintf(f, "ITEM: BOX BOUNDS %s %s %s\n0 %.17g\n0 %.17g\n%.17g %.17g\n", periodic[0] ? "pp" : "ff",
                   periodic[1] ? "pp" : "ff", periodic[2] ? "pp" : "ff", s.box[0], s.box[1], zlo, s.box[2]);
      const bool spinning = !s.angular_velocity.empty();  // rough spheres
      std::fprintf(f, "ITEM: ATOMS id type mass diameter x y z vx vy vz%s\n", spinning ? " omegax omegay omegaz" : "");
      for (std::size_t i = 0; i < s.species.size(); ++i) {
        const SpeciesSpec& a = sp[s.species[i]];  // SnapshotFile::read checked the index
        std::fprintf(f, "%zu %d %.10g %.10g %.10g %.10g %.10g %.10g %.10g %.10g", i + 1, s.species[i] + 1, a.mass,
                     a.diameter, s.position[3 * i], s.position[3 * i + 1], s.position[3 * i + 2], s.velocity[3 * i],
                     s.velocity[3 * i + 1], s.velocity[3 * i + 2]);
        if (spinning)
          std::fprintf(f, " %.10g %.10g %.10g", s.angular_velocity[3 * i], s.angular_velocity[3 * i + 1],
                       s.angular_velocity[3 * i + 2]);
        std::fputc('\n', f);
      }
  });
  if (o.quiet) return;
  std::printf("granmix export: %zu frames of %s particles to %s (LAMMPS dump)\n", frames,
              grouped(file.particles()).c_str(), out.string().c_str());
  for (std::size_t a = 0; a < sp.size(); ++a) std::printf("  type %zu = species %s\n", a + 1, sp[a].name.c_str());
}

// kExitOk, or the status of a bad option (printed).
int check_export_options(const ExportOptions& o) {
  if (o.format != "vtp" && o.format != "xyz" && o.format != "lammps") {
    print_error("--format must be vtp (ParaView), xyz (OVITO) or lammps (a LAMMPS dump), got '" + o.format + "'");
    return kExitBadInput;
  }
  if (o.every < 1) {
    print_error("--every must be at least 1");
    return kExitBadInput;
  }
  return kExitOk;
}

}  // namespace

int export_snapshots(const ExportOptions& o) {
  if (const int status = check_export_options(o); status != kExitOk) return status;
  std::unique_ptr<SnapshotFile> file;
  std::optional<io::OutputDir> out_dir;  // removed again if the export fails before writing
  const auto open_input = [&] {
    file = std::make_unique<SnapshotFile>(o.input);
    out_dir.emplace(o.out_dir);
  };
  if (const int status = check_input(open_input); status != kExitOk) return status;
  stop_on_interrupt();
  const std::string stem = fs::path(o.input).stem().string();
  try {
    if (o.format == "vtp")
      export_vtp(*file, o, stem);
    else if (o.format == "lammps")
      export_lammps(*file, o, stem);
    else
      export_xyz(*file, o, stem);
  } catch (const BadSnapshot& e) {
    print_error(e.what());
    return kExitBadInput;
  } catch (const Interrupted& e) {
    print_error(e.what());
    return kExitInterrupted;
  } catch (const std::exception& e) {
    print_error(e.what());
    return kExitFailure;
  }
  return kExitOk;
}

void add_export_command(CLI::App& app, int& exit_status) {
  auto o = std::make_shared<ExportOptions>();
  auto* cmd = app.add_subcommand("export", "Write a run's particle snapshots for ParaView (.vtp + .pvd), OVITO (.xyz) or LAMMPS tools (.lammpstrj)");
  cmd->add_option("input", o->input, "RUN.h5 with particle snapshots")->required();
  cmd->add_option("-o,--out", o->out_dir, "Output directory")->required();
  cmd->add_option("--format", o->format, "vtp (VTK XML PolyData + .pvd, ParaView), xyz (extended XYZ, OVITO) or lammps (a LAMMPS dump, RUN.lammpstrj); "
                  "default vtp");
  cmd->add_option("--every", o->every, "Export every K-th snapshot (default 1)")->check(positive_number());
  cmd->add_flag("-q,--quiet", o->quiet, "No summary");
  cmd->callback([o, &exit_status] { exit_status = export_snapshots(*o); });
}

}  // namespace granmix::cli
