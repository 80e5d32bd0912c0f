ambstudio_module(NAME core SOURCES errors.cpp)
