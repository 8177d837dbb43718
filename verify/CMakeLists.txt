# verify/: what proves and falsifies — proved LDIs, closed-loop simulation, reports, certify.
add_subdirectory(ldi)
add_subdirectory(simulate)
add_subdirectory(report)
add_subdirectory(certify)
add_subdirectory(hybrid)
