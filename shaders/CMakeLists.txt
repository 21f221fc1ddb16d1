# GLSL sources live here; each library embeds the ones it uses with a4d_embed_shaders().
# Shared GLSL/C++ struct headers are in include/ and are installed with the engine so host
# applications can fill the same structs.
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/attention4d/shaders FILES_MATCHING PATTERN "*.h")
