# com_xy = share * centroid(part) + (1 - share) * centroid(rest): grasp_nodes/planning/com_prior.py
categories:
  hammer:
    handle:
      error_mm: 1.8
      footprint_error_mm: 75.5
      share: 0.1039
    head:
      error_mm: 1.8
      footprint_error_mm: 75.5
      share: 0.8961
  laptop:
    base:
      error_mm: 3.4
      footprint_error_mm: 31.3
      share: 0.7554
    screen:
      error_mm: 3.4
      footprint_error_mm: 31.3
      share: 0.2446
  spatula:
    handle:
      error_mm: 5.4
      footprint_error_mm: 27.1
      share: 0.7396
    head:
      error_mm: 5.4
      footprint_error_mm: 27.1
      share: 0.2604
command: python -m grasp_nodes.planning.com_prior
fitted_on: the object library's instances, seeds 0-7 (true meshes and COMs)
