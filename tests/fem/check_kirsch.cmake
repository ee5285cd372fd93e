# Checks the summary.json of cases/verification/kirsch.prm against Kirsch
# (REFERENCE.md 4.1): cmake -DSUMMARY=<summary.json> -P check_kirsch.cmake
# Tolerances: 0.5 % for sigma_theta and u_r at the crown and the side
# wall. The Kirsch values themselves are checked against the closed forms at
# the wall (3 sigma1 - sigma3, 3 sigma3 - sigma1, -(a/2G)(P + Q(3 - 4 nu)))
# for the case's inputs: 20, 10 MPa, a = 13 m, E = 10 GPa, nu = 0.25.
file(READ ${SUMMARY} json)
string(JSON status GET "${json}" status)
if(NOT status STREQUAL "ok")
  message(FATAL_ERROR "kirsch: status ${status}")
endif()
set(failed FALSE)
macro(check key ref tol)
  string(JSON value GET "${json}" ${key})
  # CMake has no floating point: the comparison is done by python3.
  execute_process(COMMAND python3 -c
    "import sys; v=float(sys.argv[1]); r=float(sys.argv[2]); t=float(sys.argv[3]); print('ok' if abs(v/r-1)<=t else 'fail', abs(v/r-1))"
    ${value} ${ref} ${tol} OUTPUT_VARIABLE out OUTPUT_STRIP_TRAILING_WHITESPACE)
  message(STATUS "${key} = ${value} (reference ${ref}, tolerance ${tol}): ${out}")
  if(NOT out MATCHES "^ok")
    set(failed TRUE)
  endif()
endmacro()
# Closed forms: the scene's Kirsch values must be these (to round-off).
check(sigma_theta_crown_kirsch_MPa 50 1e-12)
check(sigma_theta_sidewall_kirsch_MPa 10 1e-12)
check(u_r_sidewall_kirsch_m -0.040625 1e-12)
# The FE solution against Kirsch.
string(JSON k GET "${json}" sigma_theta_crown_kirsch_MPa)
check(sigma_theta_crown_MPa ${k} 0.005)
string(JSON k GET "${json}" sigma_theta_sidewall_kirsch_MPa)
check(sigma_theta_sidewall_MPa ${k} 0.005)
string(JSON k GET "${json}" u_r_crown_kirsch_m)
check(u_r_crown_m ${k} 0.005)
string(JSON k GET "${json}" u_r_sidewall_kirsch_m)
check(u_r_sidewall_m ${k} 0.005)
if(failed)
  message(FATAL_ERROR "kirsch: a value is outside its tolerance")
endif()
