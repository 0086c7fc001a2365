# A minimal embedder: finds the installed Vantage package and links vantage::vantage. The two
# programs of docs/EMBEDDING.md are built and run beside the smoke test.
cmake_minimum_required(VERSION 3.25)
project(vantage_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(vantage 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE vantage::vantage)
add_executable(score_map score_map.cpp)
target_link_libraries(score_map PRIVATE vantage::vantage)
add_executable(mission_loop mission_loop.cpp)
target_link_libraries(mission_loop PRIVATE vantage::vantage)
