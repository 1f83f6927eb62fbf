// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_MANIFOLD_SPLINE_PIPELINE_H
#define CGAL_MANIFOLD_SPLINES_MANIFOLD_SPLINE_PIPELINE_H

/// \file Manifold_spline_pipeline.h
/// The steps that turn a triangle mesh of any topology into a manifold spline, in one header: a
/// coarse spline domain of the same topology and control points fitted to it (Spline_domain.h), and
/// the 1-form of its affine atlas with its singular clusters (Atlas_form_routes.h).

#include <CGAL/Manifold_splines/Atlas_form_routes.h>
#include <CGAL/Manifold_splines/Spline_domain.h>

#endif // CGAL_MANIFOLD_SPLINES_MANIFOLD_SPLINE_PIPELINE_H
