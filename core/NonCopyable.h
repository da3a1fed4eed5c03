/** @file
NonCopyable: the base of every object that registers callbacks, forces or
event handlers referring to itself (`this`, `*this`) into a Plant or a Simbody
System. The system calls into the object at its address, so a copy would
leave it calling the original and a move would leave it calling a dead
object: both are deleted. Such objects are built in place (members, or
std::unique_ptr). */
#pragma once

namespace amt {

class NonCopyable {
public:
    NonCopyable(const NonCopyable&) = delete;
    NonCopyable& operator=(const NonCopyable&) = delete;

protected:
    NonCopyable() = default;
    ~NonCopyable() = default;
};

}  // namespace amt
