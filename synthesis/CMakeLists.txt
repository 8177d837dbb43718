# synthesis/: controller design.  sdp/ is self-contained (Eigen + CHOLMOD only); lq/ needs Eigen
# only; lmi/ is the modeling layer that compiles matrix inequalities to sdp's standard form.
add_subdirectory(sdp)
add_subdirectory(lq)
add_subdirectory(lmi)
