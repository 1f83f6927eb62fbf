// Reads a mesh (OFF, OBJ, PLY, STL), validates it and prints the report.
// Usage: validate_mesh FILE [--orient] [--split] [--components]
//   --orient      re-orient an orientable but inconsistently oriented input
//   --split       split non-manifold vertices
//   --components  accept several connected components
// Exit code 0 when the mesh is accepted, 1 when it is refused (the report says why).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Manifold_splines/Mesh_validation.h>

#include <iostream>
#include <string>

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef CGAL::Surface_mesh<K::Point_3> Mesh;
namespace MS = CGAL::Manifold_splines;

int main(int argc, char** argv)
{
  if(argc < 2) {
    std::cerr << "usage: " << argv[0] << " FILE [--orient] [--split] [--components]\n";
    return 1;
  }
  MS::Mesh_reading_options options;
  for(int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if(a == "--orient") options.orient_if_possible = true;
    else if(a == "--split") options.split_non_manifold_vertices = true;
    else if(a == "--components") options.allow_several_components = true;
    else {
      std::cerr << "unknown option " << a << "\n";
      return 1;
    }
  }
  Mesh mesh;
  try {
    const MS::Mesh_validation_report report = MS::read_triangle_mesh(argv[1], mesh, options);
    std::cout << report.to_string();
    std::cout << "accepted: " << num_vertices(mesh) << " vertices, " << num_faces(mesh) << " faces\n";
    return 0;
  } catch(const MS::Invalid_mesh& e) {
    // The report lists every problem with its reason code and the first offending elements.
    std::cout << e.report().to_string();
    for(const MS::Mesh_issue& issue : e.report().issues)
      if(issue.severity == MS::Severity::error) std::cout << "refused: " << MS::to_string(issue.problem) << "\n";
    return 1;
  }
}
