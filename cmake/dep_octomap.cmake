# OctoMap (Debian's liboctomap-dev): the .bt/.ot export of tiles. Its config defines the imported
# targets octomap and octomath.
find_package(octomap CONFIG REQUIRED PATHS /usr/share/octomap)
