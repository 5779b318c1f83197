# dasr::properties — rapidcheck generators and property checkers, shared by tests and campaigns.
# Static and linked only into executables: Debian's librapidcheck.a is not position independent.
add_library(dasr_properties STATIC closed_loop.cc generators.cc)
add_library(dasr::properties ALIAS dasr_properties)
target_include_directories(dasr_properties PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dasr_properties PUBLIC dasr::engine rapidcheck PRIVATE fmt::fmt)
