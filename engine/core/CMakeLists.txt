ambstudio_module(NAME core SOURCES errors.cpp number_text.cpp)
