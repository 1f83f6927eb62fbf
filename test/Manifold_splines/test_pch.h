// Precompiled header shared by every test executable (CGAL + Eigen parse once).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Exact_rational.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Polyhedron_3.h>
#include <Eigen/Sparse>
#include <Eigen/Dense>
#include <gtest/gtest.h>
#include <vector>
#include <array>
#include <random>
#include <string>
