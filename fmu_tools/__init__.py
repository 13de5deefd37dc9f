"""FMU packaging infrastructure: table-driven pythonfmu slaves, modelDescription post-processing,
status shim, host recipes (see docs/fmu_hosts.md).

The run-time part (:mod:`fmu_src.fmi_slave`: GuardedSlave, FmuVariable, the work-arounds) lives
in ``fmu_src`` because it is shipped inside the FMU; the modules here are build/test tools.
"""
