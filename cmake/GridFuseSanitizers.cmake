# GRIDFUSE_SANITIZE=ON instruments everything (core, plugins, tests) with AddressSanitizer and
# UndefinedBehaviorSanitizer, including float-cast-overflow (which GCC leaves out of `undefined`:
# a NaN or huge double converted to an int). Any finding aborts the test that caused it.
if(GRIDFUSE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined,float-cast-overflow -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
endif()
