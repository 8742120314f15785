// What an instance is: DATASET.md's category ids (version 2), written as `categories` and in
// images[].instances. Its own header so that the spec (scene_meshes[].category) names them too.
#pragma once

namespace berrysynth::scene {

// Fruit and peduncles are annotated (masks, boxes, keypoints); every category appears in the
// instance map.
enum class Category { kFruit = 1, kPlant = 2, kPeduncle = 3, kFlower = 4, kGround = 5, kOther = 6 };
inline constexpr int kCategoryCount = 6;
const char* CategoryName(Category c);           // "strawberry", "plant", ...
const char* CategorySupercategory(Category c);  // "fruit", "foliage", ...
inline bool Annotated(Category c) { return c == Category::kFruit || c == Category::kPeduncle; }

}  // namespace berrysynth::scene
