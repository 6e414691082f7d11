cmake_minimum_required(VERSION 3.8)
project(brake_bench_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(std_msgs REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter Development)

set(msg_files
  "msg/SignalChunk.msg"
  "msg/OperatingPoint.msg"
  "msg/SpectrumPeaks.msg"
  "msg/SquealEvent.msg"
  "msg/UnstableMode.msg"
  "msg/CeaPrediction.msg"
  "msg/BenchStatus.msg"
  "msg/FrfEstimate.msg"
)
set(srv_files
  "srv/StartRun.srv"
  "srv/StopRun.srv"
  "srv/GetBenchStatus.srv"
  "srv/SetSetpoints.srv"
  "srv/QueryCea.srv"
)

rosidl_generate_interfaces(${PROJECT_NAME}
  ${msg_files}
  ${srv_files}
  DEPENDENCIES std_msgs builtin_interfaces
)

# The PyPI wheels export the include path of the machine they were built on
# (/opt/python/...); point such paths at this interpreter's headers instead.
get_property(_imported DIRECTORY PROPERTY IMPORTED_TARGETS)
foreach(_target IN LISTS _imported)
  get_target_property(_dirs ${_target} INTERFACE_INCLUDE_DIRECTORIES)
  if(_dirs)
    set(_fixed "")
    foreach(_dir IN LISTS _dirs)
      if(_dir MATCHES "^/opt/python/")
        list(APPEND _fixed ${Python3_INCLUDE_DIRS})
      else()
        list(APPEND _fixed ${_dir})
      endif()
    endforeach()
    set_target_properties(${_target} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_fixed}")
  endif()
endforeach()

ament_export_dependencies(rosidl_default_runtime)
ament_package()
