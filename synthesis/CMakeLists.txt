# synthesis/: controller design.  sdp/ is self-contained (Eigen + CHOLMOD only).
add_subdirectory(sdp)
