# CMake generated Testfile for 
# Source directory: /work/main
# Build directory: /work/main/build/release
# 
# This file includes the relevant testing commands required for 
# testing this directory and lists subdirectories to be tested as well.
subdirs("idl")
subdirs("core")
subdirs("messages")
subdirs("field_service")
subdirs("scenario")
subdirs("coordinator")
subdirs("agent")
subdirs("dds")
subdirs("runtime")
subdirs("sim")
subdirs("launcher")
subdirs("cli")
subdirs("tests")
subdirs("bench")
