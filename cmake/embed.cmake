# embed_file(OUT_CPP INPUT SYMBOL): generates OUT_CPP defining `const std::string_view SYMBOL`
# holding the bytes of INPUT, regenerated whenever INPUT changes.
function(embed_file out_cpp input symbol)
  add_custom_command(
    OUTPUT ${out_cpp}
    COMMAND ${CMAKE_COMMAND} -DINPUT=${input} -DOUTPUT=${out_cpp} -DSYMBOL=${symbol} -P ${PROJECT_SOURCE_DIR}/cmake/embed_run.cmake
    DEPENDS ${input} ${PROJECT_SOURCE_DIR}/cmake/embed_run.cmake
    COMMENT "Embedding ${input}")
endfunction()
