# DDS Security (issue 14, docs/security.md): the real navigation and avoidance services secured,
# against participants without credentials (Fast DDS, Eclipse Cyclone DDS) or with another CA's;
# per-identity publish grants, in-process and as a service.
dsaa_test(test_dds_security SOURCES test_dds_security.cpp
  DEPS dsaa_cyclone_probe_support dsaa_test_support dsaa_runtime TIMEOUT 240 LABELS integration multiprocess)
if(TARGET test_dds_security)
  add_dependencies(test_dds_security dsaa-cyclone-probe navigation avoidance dds_secrets)
endif()

# The cost of security on the request -> answer round trip between two processes (docs/security.md).
dsaa_benchmark(bench_dds_security SOURCES bench_dds_security.cpp DEPS dsaa_runtime dsaa_process)

# Secured start-up (docs/security.md, "Start-up"): ten secured services at once, each repairing
# the pairs Fast DDS 2.9.1 leaves unauthenticated by its join check.
dsaa_test(test_dds_security_startup SOURCES test_dds_security_startup.cpp
  DEPS dsaa_test_support dsaa_runtime TIMEOUT 240 LABELS integration multiprocess)
if(TARGET test_dds_security_startup)
  add_dependencies(test_dds_security_startup navigation dds_secrets)
endif()
