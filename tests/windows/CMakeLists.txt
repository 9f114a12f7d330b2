# The Windows build's binaries, read without running them: the machine of the DLL and of every
# executable, the DLL's exports against egopose.h, its imported DLLs against the committed list
# for this processor (label windows_pe: the only tests a Windows ARM64 build can run here).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64)$")
  set(machine ARM64)
  set(expected ${CMAKE_CURRENT_SOURCE_DIR}/egopose_dll_imports_arm64.txt)
else()
  set(machine AMD64)
  set(expected ${CMAKE_CURRENT_SOURCE_DIR}/egopose_dll_imports_x64.txt)
endif()
add_test(NAME windows_pe_headers
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_pe_headers.sh ${PROJECT_BINARY_DIR} ${machine} ${expected}
                 ${PROJECT_SOURCE_DIR}/platform/egopose.h)
set_tests_properties(windows_pe_headers PROPERTIES LABELS windows_pe)
