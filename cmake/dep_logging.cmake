# spdlog (Debian builds it against the system fmt).
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
