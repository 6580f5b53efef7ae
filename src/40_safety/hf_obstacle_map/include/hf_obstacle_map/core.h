#pragma once
namespace hf_obstacle_map { const char* version(); }
