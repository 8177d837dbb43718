namespace trailercert::lattice {}
