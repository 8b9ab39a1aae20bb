# The domains of the io layer, one folder and one static library each (io/<domain>/, needlesteer_io_<domain>),
# and which other domains each may include. This table is the only statement of those dependencies:
# io/CMakeLists.txt links exactly these, and the test `layers.includes` (cmake/check_includes.cmake) fails on
# any #include that it does not allow. Every domain may use the engine.
set(NEEDLESTEER_IO_DOMAINS common imaging meshing devices camera recording files guidance)
set(NEEDLESTEER_IO_USES_common "")                                # file text, library versions
set(NEEDLESTEER_IO_USES_imaging "")                               # CT import, phantom, segmentation, label files
set(NEEDLESTEER_IO_USES_meshing common imaging)                   # CGAL tetrahedra, surfaces, quality, mesh files
set(NEEDLESTEER_IO_USES_devices "")                               # OpenIGTLink, robot links, robot-sim, tracker
set(NEEDLESTEER_IO_USES_camera "")                                # frames, intrinsics, calibration, video, AR drawing
set(NEEDLESTEER_IO_USES_recording common camera)                  # recording writer and reader, replay timeline
set(NEEDLESTEER_IO_USES_files common imaging meshing)             # case, scene and scenario files
set(NEEDLESTEER_IO_USES_guidance camera devices files recording)  # live session, foam registration
