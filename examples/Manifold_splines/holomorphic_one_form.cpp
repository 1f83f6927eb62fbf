// Holomorphic 1-form of a closed triangle mesh of genus g >= 1: the genus, the period matrix, and the
// zeros of the chosen form (2g - 2 counted with multiplicity).
// Usage: holomorphic_one_form [FILE]   (OFF, OBJ, PLY or STL; default: a generated 40 x 20 torus of
// radii R = 2 and r = 1, whose smooth counterpart has the period matrix i sqrt(R^2 - r^2) / r = 1.732i)
// Exit code EXIT_SUCCESS on success, EXIT_FAILURE when the input is refused or has no holomorphic
// form (e.g. genus 0), 2 when a numerical self-check fails.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Manifold_splines/Holomorphic_one_form.h>
#include <CGAL/Manifold_splines/Mesh_validation.h>

#include "generated_torus.h"

#include <cmath>
#include <cstdlib>
#include <iostream>

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef CGAL::Surface_mesh<K::Point_3> Mesh;
namespace MS = CGAL::Manifold_splines;

int main(int argc, char** argv)
{
  Mesh tm;
  try {
    if(argc > 1) MS::read_triangle_mesh(argv[1], tm); // validates; throws Invalid_mesh with the report
    else tm = generated_torus(40, 20); // radii 2 and 1

    // homology, harmonic basis (one factorization), conjugates, period matrix, the form of minimal
    // distortion and its zeros; the zero checks throw Numerical_failure when they fail
    CGAL::Holomorphic_one_form<Mesh> hf(tm);

    std::cout << num_vertices(tm) << " vertices, " << num_faces(tm) << " faces, genus " << hf.genus() << "\n";
    std::cout << "period matrix tau (" << hf.genus() << " x " << hf.genus() << "):\n";
    for(long i = 0; i < hf.genus(); ++i) {
      for(long j = 0; j < hf.genus(); ++j)
        std::cout << "  " << hf.period_matrix()(i, j).real() << (hf.period_matrix()(i, j).imag() < 0 ? " - " : " + ")
                  << std::abs(hf.period_matrix()(i, j).imag()) << "i";
      std::cout << "\n";
    }
    std::cout << "harmonic basis: closedness " << hf.harmonic_basis().closedness_residual() << ", co-closedness "
              << hf.harmonic_basis().coclosedness_residual() << "; |L^2 + I| = " << hf.conjugation_defect() << "\n";

    const CGAL::One_form_zeros<Mesh>& zeros = hf.zeros();
    std::cout << zeros.number_of_clusters() << " zero(s), total multiplicity " << zeros.multiplicity_total()
              << " (2g - 2 = " << hf.expected_zero_total() << ")\n";
    for(const MS::Zero_cluster& z : zeros.clusters())
      std::cout << "  multiplicity " << z.multiplicity << " at (" << z.position[0] << ", " << z.position[1] << ", "
                << z.position[2] << "), " << z.vertices.size() << " vertices and " << z.faces.size() << " faces\n";
    std::cout << "flipped image faces outside the zeros: " << zeros.flipped_faces_outside_zeros() << "\n";
    return EXIT_SUCCESS;
  } catch(const MS::Invalid_mesh& e) {
    std::cerr << "refused: " << e.what() << "\n" << e.report().to_string();
    return EXIT_FAILURE;
  } catch(const MS::Invalid_input& e) { // includes No_holomorphic_one_form (genus 0, boundary, ...)
    std::cerr << "no holomorphic 1-form: " << e.what() << "\n";
    return EXIT_FAILURE;
  } catch(const MS::Numerical_failure& e) {
    std::cerr << "self-check failed: " << e.what() << "\n";
    return 2;
  }
}
