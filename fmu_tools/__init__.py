"""FMU packaging infrastructure: table-driven pythonfmu slaves, modelDescription post-processing,
status shim, host recipes (see docs/fmu_hosts.md).

Only :mod:`fmu_tools.slave_support` is needed at FMU run time (it is shipped inside the FMU);
the other modules are build/test tools.
"""
