# GRIDFUSE_SANITIZE=ON instruments everything (core, plugins, tests) with ASan + UBSan.
if(GRIDFUSE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
