// Composed into integrate when the scene has no obstacles: nothing to guard.

fn obstacle_guard(x: ptr<function, vec3<f32>>, v: ptr<function, vec3<f32>>) -> bool {
    return false;
}
