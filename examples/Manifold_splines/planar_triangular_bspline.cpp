// A quadratic triangular B-spline (DMS spline) over a small planar triangulation: automatic knot
// clouds, control points from the blossom of a polynomial (which the spline then reproduces
// exactly), evaluation with derivatives.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Manifold_splines/Triangular_bspline_2.h>

#include <cmath>
#include <iostream>

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef K::Point_2 Point_2;
typedef CGAL::Triangular_bspline_2<K> Spline; // scalar values

int main()
{
  // a 3x3 grid of the square [0,3]^2, 18 counter-clockwise triangles
  std::vector<Point_2> vertices;
  std::vector<Spline::Triangle> triangles;
  for(int j = 0; j <= 3; ++j)
    for(int i = 0; i <= 3; ++i) vertices.emplace_back(i, j);
  for(std::size_t j = 0; j < 3; ++j)
    for(std::size_t i = 0; i < 3; ++i) {
      const std::size_t a = 4 * j + i, b = a + 1, c = a + 5, d = a + 4;
      triangles.push_back({a, b, c});
      triangles.push_back({a, c, d});
    }
  Spline spline(vertices, triangles, /*degree=*/2); // knot clouds placed automatically (seeded)

  // p(x,y) = x*y - y^2 has the blossom P(a,b) = (a_x b_y + a_y b_x)/2 - a_y b_y
  spline.set_control_points_from_blossom([](const std::vector<Point_2>& U) {
    return 0.5 * (U[0].x() * U[1].y() + U[0].y() * U[1].x()) - U[0].y() * U[1].y();
  });

  double max_error = 0;
  for(double x = 0.05; x < 3; x += 0.37)
    for(double y = 0.05; y < 3; y += 0.41) {
      const Spline::Jet j = spline.evaluate(Point_2(x, y), /*derivative_order=*/1);
      max_error = (std::max)(max_error, std::abs(j.value(0) - (x * y - y * y)));
      max_error = (std::max)(max_error, std::abs(j.dx(0) - y));
      max_error = (std::max)(max_error, std::abs(j.dy(0) - (x - 2 * y)));
    }
  std::cout << spline.number_of_basis_functions() << " basis functions; max error of value and gradient "
            << "against the reproduced polynomial: " << max_error << "\n";
  try {
    spline.evaluate(Point_2(5, 5));
  } catch(const CGAL::Manifold_splines::Out_of_domain& e) {
    std::cout << "outside the domain: " << e.what() << "\n";
  }
  return max_error < 1e-10 ? 0 : 1;
}
