# CLIP: tokenizer, preprocessing, a user's ONNX export through ONNX Runtime, scores over views.
atlas_library(atlas_clip clip_vocabulary.cpp clip_text.cpp clip_tokenizer.cpp clip_preprocess.cpp clip_score.cpp)
target_link_libraries(atlas_clip PUBLIC atlas_image atlas_parallel PRIVATE ICU::uc ZLIB::ZLIB)
if(TARGET atlas_onnxruntime)
  target_sources(atlas_clip PRIVATE clip_model_ort.cpp)
  target_link_libraries(atlas_clip PRIVATE atlas_onnxruntime)
else()
  target_sources(atlas_clip PRIVATE clip_model_none.cpp)
endif()
