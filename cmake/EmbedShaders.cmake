# a4d_embed_shaders(<target> <shader>...)
# Compiles each GLSL file with glslangValidator (Vulkan 1.3 SPIR-V) into a header that holds the
# words as `const uint32_t <name>_<stage>_spv[]` (id_pass.vert → id_pass_vert_spv.h), and puts
# the headers on <target>'s include path. Includes (shaders/include) are tracked via depfiles.
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)

function(a4d_embed_shaders target)
  set(out_dir ${PROJECT_BINARY_DIR}/generated/shaders)
  file(MAKE_DIRECTORY ${out_dir})
  set(headers)
  foreach(shader IN LISTS ARGN)
    get_filename_component(source ${shader} ABSOLUTE)
    get_filename_component(name ${shader} NAME)
    string(REPLACE "." "_" symbol "${name}")
    set(symbol "${symbol}_spv")
    set(header ${out_dir}/${symbol}.h)
    add_custom_command(
      OUTPUT ${header}
      COMMAND ${GLSLANG_VALIDATOR} -V --target-env vulkan1.3 -I${PROJECT_SOURCE_DIR}/shaders/include
              --vn ${symbol} --depfile ${header}.d -o ${header} ${source}
      DEPENDS ${source}
      DEPFILE ${header}.d
      COMMENT "Compiling shader ${name}"
      VERBATIM)
    list(APPEND headers ${header})
  endforeach()
  add_custom_target(${target}_shaders DEPENDS ${headers})
  # Headers of several libraries share one folder; each library waits for its own.
  add_dependencies(${target} ${target}_shaders)
  target_include_directories(${target} PRIVATE $<BUILD_INTERFACE:${out_dir}> $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/shaders/include>)
endfunction()
