weft_add_plugin(rigid rigid.cpp)
