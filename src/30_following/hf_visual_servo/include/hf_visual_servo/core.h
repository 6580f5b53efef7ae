#pragma once
namespace hf_visual_servo { const char* version(); }
