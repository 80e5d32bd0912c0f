ambstudio_module(NAME jobs
  SOURCES thread_pool.cpp
  DEPENDS core
  LIBRARIES PRIVATE TBB::tbb)
