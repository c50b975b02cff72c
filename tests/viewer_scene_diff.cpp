// Fraction of the scene's pixels that differ between two screenshots of
// granmix-viewer (the scene rectangle from its scripted-mode stdout):
//   viewer_scene_diff A.png B.png VIEWER_STDOUT.txt
// Prints the fraction; used by the mouse-interaction test.
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>
#include <vtkSmartPointer.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace {

vtkSmartPointer<vtkImageData> read_png(const char* file) {
  vtkNew<vtkPNGReader> reader;
  reader->SetFileName(file);
  reader->Update();
  vtkSmartPointer<vtkImageData> img = reader->GetOutput();
  return img;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: viewer_scene_diff A.png B.png VIEWER_STDOUT.txt\n");
    return 2;
  }
  auto a = read_png(argv[1]);
  auto b = read_png(argv[2]);
  int da[3], db[3];
  a->GetDimensions(da);
  b->GetDimensions(db);
  if (da[0] != db[0] || da[1] != db[1] || da[0] == 0) {
    std::printf("FAIL images differ in size or are empty\n");
    return 1;
  }
  int x = 0, y = 0, w = 0, h = 0;
  std::ifstream in(argv[3]);
  for (std::string line; std::getline(in, line);) {
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    if (key == "scene_rect") ls >> x >> y >> w >> h;
  }
  if (w <= 0 || h <= 0) {
    std::printf("FAIL no scene_rect in %s\n", argv[3]);
    return 1;
  }
  long differ = 0, total = 0;
  const int comps = a->GetNumberOfScalarComponents();
  for (int row = y; row < y + h; ++row) {
    const int vtk_row = da[1] - 1 - row;  // VTK images start at the bottom
    for (int col = x; col < x + w; ++col) {
      bool same = true;
      for (int c = 0; c < 3 && c < comps; ++c) {
        const int pa = static_cast<int>(a->GetScalarComponentAsDouble(col, vtk_row, 0, c));
        const int pb = static_cast<int>(b->GetScalarComponentAsDouble(col, vtk_row, 0, c));
        if (std::abs(pa - pb) > 8) same = false;
      }
      differ += same ? 0 : 1;
      ++total;
    }
  }
  std::printf("%.6f\n", static_cast<double>(differ) / static_cast<double>(total));
  return 0;
}
