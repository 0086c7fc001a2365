# A minimal embedder: finds the installed Vantage package and links vantage::vantage.
cmake_minimum_required(VERSION 3.25)
project(vantage_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(vantage 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE vantage::vantage)
