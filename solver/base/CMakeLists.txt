# base: errors and status codes, allocation (NaN-filled in Debug builds), atomic files
target_sources(pfcell_core PRIVATE pf_util.c)
