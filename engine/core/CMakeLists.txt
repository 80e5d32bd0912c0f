ambstudio_module(NAME core SOURCES errors.cpp message_text.cpp)
